semiactive_add_test(observer_design_test SOURCES observer_design_test.cpp
                    LIBS semiactive_observer_design semiactive_model semiactive_io)
semiactive_add_test(extended_observer_test SOURCES extended_observer_test.cpp
                    LIBS semiactive_observer_design semiactive_model semiactive_io semiactive_test_support)
semiactive_add_test(gain_file_test SOURCES gain_file_test.cpp LIBS semiactive_observer_design semiactive_model semiactive_io)

# The command-line test runs the program as a user would (its own copy of the runner's target file).
if(TARGET observer_design_test)
  add_library(semiactive_observer_cli_runner INTERFACE)
  target_compile_definitions(semiactive_observer_cli_runner INTERFACE SEMIACTIVE_CLI="$<TARGET_FILE:semiactive_cli>")
  target_include_directories(semiactive_observer_cli_runner INTERFACE ${PROJECT_SOURCE_DIR}/tests/apps)
  semiactive_add_test(observer_command_test SOURCES observer_command_test.cpp
                      LIBS semiactive_observer_design semiactive_model semiactive_io semiactive_observer_cli_runner
                           nlohmann_json::nlohmann_json)
  add_dependencies(observer_command_test semiactive_cli)
endif()
semiactive_add_test(damping_robustness_test SOURCES damping_robustness_test.cpp
                    LIBS semiactive_observer_design semiactive_model semiactive_io)
semiactive_add_test(gain_schedule_test SOURCES gain_schedule_test.cpp
                    LIBS semiactive_observer_design semiactive_model semiactive_io)
semiactive_add_test(kalman_observer_test SOURCES kalman_observer_test.cpp
                    LIBS semiactive_observer_design semiactive_model semiactive_io semiactive_test_support)
semiactive_add_test(gain_source_test SOURCES gain_source_test.cpp LIBS semiactive_observer_design semiactive_model semiactive_io)
