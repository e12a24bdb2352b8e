# semiactive_add_component(NAME DEPENDS dep...)  builds src/<NAME>/*.cpp into semiactive_<NAME>.
function(semiactive_add_component name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)  # a component being written: headers only so far
    add_library(semiactive_${name} INTERFACE)
    target_link_libraries(semiactive_${name} INTERFACE semiactive_options Eigen3::Eigen ${ARG_DEPENDS})
    return()
  endif()
  add_library(semiactive_${name} STATIC ${sources})
  # Position-independent: the Python module (python/) links these archives into a shared object.
  set_target_properties(semiactive_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(semiactive_${name} PUBLIC semiactive_options Eigen3::Eigen ${ARG_DEPENDS})
endfunction()

# semiactive_add_test(NAME SOURCES src... LIBS lib...)  one GoogleTest executable, its tests in ctest.
function(semiactive_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  # Several people write in one tree: a development build may skip a test whose file is not there yet.
  if(SEMIACTIVE_SKIP_INCOMPLETE)
    foreach(source IN LISTS ARG_SOURCES)
      cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} OUTPUT_VARIABLE source_path)
      if(NOT EXISTS ${source_path})
        message(WARNING "skipping test ${name}: ${source} does not exist yet")
        return()
      endif()
    endforeach()
  endif()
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
