# The installed package seen from another project (tests/install/consumer): `cmake --install` into a
# scratch prefix, find_package(semiactive), link the real-time core, one control step, a link line
# without IPOPT, CSDP or toml++. Installing copies the whole build: the test runs after it is built.
add_test(NAME Install.ConsumerLinksOnlyTheRealTimeCore
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-test "-DGENERATOR=${CMAKE_GENERATOR}"
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build_consumer.cmake)
set_tests_properties(Install.ConsumerLinksOnlyTheRealTimeCore PROPERTIES TIMEOUT 300)

# The installed program reads the data installed with it, run from outside the source tree.
add_test(NAME Install.ProgramReadsItsInstalledData
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/program-test
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/installed_program.cmake)
set_tests_properties(Install.ProgramReadsItsInstalledData PROPERTIES TIMEOUT 300)
