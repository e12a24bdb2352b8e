# semiactive_add_component(NAME [DEPENDS dep...] [PRIVATE_DEPENDS dep...])  builds src/<NAME>/*.cpp into
# the static library semiactive_<NAME>, installed and exported as semiactive::<NAME>. DEPENDS are the
# libraries its headers need (handed on to its users), PRIVATE_DEPENDS those only its sources need.
function(semiactive_add_component name)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(semiactive_${name} STATIC ${sources})
  # Position-independent: the Python module (python/) links these archives into a shared object.
  set_target_properties(semiactive_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  target_link_libraries(semiactive_${name} PUBLIC semiactive_options Eigen3::Eigen ${ARG_DEPENDS})
  target_link_libraries(semiactive_${name} PRIVATE ${ARG_PRIVATE_DEPENDS})
  install(TARGETS semiactive_${name} EXPORT semiactiveTargets)
endfunction()

# semiactive_add_test(NAME SOURCES src... LIBS lib...)  one GoogleTest executable, its tests in ctest.
function(semiactive_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE semiactive_options ${ARG_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endfunction()

# semiactive_add_benchmark(NAME SOURCES src... LIBS lib...)
function(semiactive_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE semiactive_options ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main)
endfunction()
