# Tests of the command-line program, run as a user would.
add_library(semiactive_cli_runner INTERFACE)
target_compile_definitions(semiactive_cli_runner INTERFACE SEMIACTIVE_CLI="$<TARGET_FILE:semiactive_cli>")
semiactive_add_test(model_command_test SOURCES model_command_test.cpp
                    LIBS semiactive_io semiactive_model semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(model_command_test semiactive_cli)
semiactive_add_test(simulation_commands_test SOURCES simulation_commands_test.cpp
                    LIBS semiactive_io semiactive_cli_runner)
add_dependencies(simulation_commands_test semiactive_cli)
semiactive_add_test(argument_checks_test
                    SOURCES argument_checks_test.cpp ${PROJECT_SOURCE_DIR}/apps/semiactive/argument_checks.cpp
                    LIBS semiactive_catalogue nlohmann_json::nlohmann_json)
semiactive_add_test(child_process_test
                    SOURCES child_process_test.cpp ${PROJECT_SOURCE_DIR}/apps/semiactive/child_process.cpp)
semiactive_add_test(study_command_test SOURCES study_command_test.cpp
                    LIBS semiactive_io semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(study_command_test semiactive_cli)
# The soak of scripts/soak.py, short: every real-time controller through every fault class (half a second
# each), in the simulator and through the C interface; the full soak (figures in docs/reliability.md) is run
# by hand.
find_program(soak_python3 python3)
if(soak_python3)
  add_test(NAME Soak.ShortAllControllersAllFaults
           COMMAND ${soak_python3} ${PROJECT_SOURCE_DIR}/scripts/soak.py $<TARGET_FILE:semiactive_cli>
                   ${CMAKE_CURRENT_BINARY_DIR}/soak-short --seconds 0.5 --skip optimal-mpc,replay
                   --capi-replay $<TARGET_FILE:semiactive_capi_replay>)
  set_tests_properties(Soak.ShortAllControllersAllFaults PROPERTIES TIMEOUT 300
                       ENVIRONMENT "SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
semiactive_add_test(hil_command_test SOURCES hil_command_test.cpp
                    LIBS semiactive_hil semiactive_io semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(hil_command_test semiactive_cli)
semiactive_add_test(qp_command_test SOURCES qp_command_test.cpp LIBS semiactive_io semiactive_cli_runner
                    nlohmann_json::nlohmann_json)
add_dependencies(qp_command_test semiactive_cli)
semiactive_add_test(limit_command_test SOURCES limit_command_test.cpp
                    LIBS semiactive_io semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(limit_command_test semiactive_cli)
semiactive_add_test(road_command_test SOURCES road_command_test.cpp
                    LIBS semiactive_io semiactive_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(road_command_test semiactive_cli)
