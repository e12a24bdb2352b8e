# Test support: a global allocation counter for the real-time tests.
add_library(semiactive_test_support STATIC support/allocation_counter.cpp)
target_link_libraries(semiactive_test_support PUBLIC semiactive_options)
# A competing CPU load for the real-time measurements of the ECU link (BENCHMARKS.md).
add_executable(semiactive_cpu_load support/cpu_load.cpp)
target_link_libraries(semiactive_cpu_load PRIVATE semiactive_options)

foreach(component IN LISTS SEMIACTIVE_COMPONENTS ITEMS apps install build_options core_headers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
semiactive_add_test(allocation_counter_test SOURCES support/allocation_counter_test.cpp
                    LIBS semiactive_test_support Eigen3::Eigen)
