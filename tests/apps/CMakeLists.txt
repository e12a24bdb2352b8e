# Tests of the command-line program, run as a user would.
add_library(semiactive_cli_runner INTERFACE)
target_compile_definitions(semiactive_cli_runner INTERFACE SEMIACTIVE_CLI="$<TARGET_FILE:semiactive_cli>")
semiactive_add_test(model_command_test SOURCES model_command_test.cpp
                    LIBS semiactive_io semiactive_model semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(model_command_test semiactive_cli)
semiactive_add_test(hil_command_test SOURCES hil_command_test.cpp
                    LIBS semiactive_ecu semiactive_io semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(hil_command_test semiactive_cli)
