# Programs that show the library from the outside. The C example is compiled as C99 by a C compiler, as
# ECU code would be, and linked with the C interface.
enable_language(C)
add_executable(ecu_loop_c c/ecu_loop.c)
set_target_properties(ecu_loop_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(ecu_loop_c PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(ecu_loop_c PRIVATE semiactive_capi m)
if(SEMIACTIVE_BUILD_TESTS)
  add_test(NAME CExample.LoopRunsWithAdmissibleCommands
           COMMAND ecu_loop_c ${PROJECT_SOURCE_DIR}/data/vehicles/sedan.toml lpv-mpc)
  set_tests_properties(CExample.LoopRunsWithAdmissibleCommands PROPERTIES
                       ENVIRONMENT "SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data" TIMEOUT 120)
endif()
