# The installed package seen from other projects: `cmake --install` into a scratch prefix, find_package
# (semiactive), build a consumer, run it, read its link line. Installing copies the whole build: the tests
# run after it is built.
#  - consumer: links the real-time core (semiactive::control), one LPV MPC step; no IPOPT, CSDP or toml++.
#  - capi_consumer: a C program linking the C interface (semiactive::capi), the control loop of
#    examples/c/ecu_loop.c; no IPOPT and none of the simulator's or the offline laws' libraries (CSDP and
#    toml++ are allowed: the settings text is TOML, and a gain observer may be designed at start-up).
add_test(NAME Install.ConsumerLinksOnlyTheRealTimeCore
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-test "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DLINKED=semiactive::control -DEXPECTED=semiactive_control
                 "-DFORBIDDEN=ipopt;libsdp;csdp;toml;coinmumps;lapack"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_consumer.cmake)
set_tests_properties(Install.ConsumerLinksOnlyTheRealTimeCore PROPERTIES TIMEOUT 300)

enable_language(C)
set(simulator_and_offline_libraries
    ipopt coinmumps dmumps semiactive_optimal semiactive_catalogue semiactive_road semiactive_damper
    semiactive_plant semiactive_sim semiactive_metrics semiactive_run semiactive_sweep semiactive_study
    semiactive_hil)
add_test(NAME Install.CInterfaceLinksNeitherTheSimulatorNorIpopt
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/capi_consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/capi-consumer-test "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DLINKED=semiactive::capi -DEXPECTED=semiactive_capi
                 "-DFORBIDDEN=${simulator_and_offline_libraries}"
                 "-DCONSUMER_OPTIONS=-DCMAKE_C_COMPILER=${CMAKE_C_COMPILER};-DEXAMPLE_SOURCE=${PROJECT_SOURCE_DIR}/examples/c/ecu_loop.c"
                 "-DCONSUMER_ARGS=${PROJECT_SOURCE_DIR}/data/vehicles/sedan.toml;lpv-mpc"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_consumer.cmake)
set_tests_properties(Install.CInterfaceLinksNeitherTheSimulatorNorIpopt PROPERTIES TIMEOUT 300)

# The installed program reads the data installed with it, run from outside the source tree.
add_test(NAME Install.ProgramReadsItsInstalledData
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/program-test
                 -DPYTHON_INSTALL_DIR=${SEMIACTIVE_PYTHON_INSTALL_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_program.cmake)
set_tests_properties(Install.ProgramReadsItsInstalledData PROPERTIES TIMEOUT 300)
