# The build without the optional back ends (SEMIACTIVE_WITH_IPOPT=OFF, SEMIACTIVE_WITH_CSDP=OFF), kept
# working by the usual build (CI's, with both) without a second full build:
# - without_backends_test: optimal-mpc and the LMI design say they are unavailable. In a build without the
#   back ends it links their libraries; in a build with them it compiles the two components' sources again
#   with both back ends off (a few files: the other components do not depend on the option), warnings as
#   errors, and links neither IPOPT nor CSDP.
# - BuildOptions.ConfiguresWithoutIpoptAndCsdp (a build with them): a fresh configuration with both OFF.
if(NOT SEMIACTIVE_WITH_IPOPT AND NOT SEMIACTIVE_WITH_CSDP)
  semiactive_add_test(without_backends_test SOURCES without_backends_test.cpp
                      LIBS semiactive_optimal semiactive_observer_design semiactive_io)
elseif(SEMIACTIVE_WITH_IPOPT AND SEMIACTIVE_WITH_CSDP)
  file(GLOB backend_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/optimal/*.cpp
       ${PROJECT_SOURCE_DIR}/src/observer_design/*.cpp)
  semiactive_add_test(without_backends_test SOURCES without_backends_test.cpp ${backend_sources}
                      LIBS semiactive_control semiactive_observer semiactive_io nlohmann_json::nlohmann_json)
  target_compile_definitions(without_backends_test PRIVATE SEMIACTIVE_WITH_IPOPT=0 SEMIACTIVE_WITH_CSDP=0)
  set_target_properties(without_backends_test PROPERTIES COMPILE_WARNING_AS_ERROR ON)

  add_test(NAME BuildOptions.ConfiguresWithoutIpoptAndCsdp
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/without-backends
                   "-DGENERATOR=${CMAKE_GENERATOR}" -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/configure_without_backends.cmake)
  set_tests_properties(BuildOptions.ConfiguresWithoutIpoptAndCsdp PROPERTIES TIMEOUT 300)
endif()
