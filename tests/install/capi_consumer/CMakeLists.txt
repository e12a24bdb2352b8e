# A C program outside semiactive that uses its installed package as ECU code would: it links the C interface
# only (semiactive::capi) and runs the control loop of semiactive's examples/c/ecu_loop.c (a controller
# from a vehicle file and a settings text, 400 steps, every command checked admissible). The C interface's
# archives are C++: the project enables CXX so that CMake links with the C++ run-time.
cmake_minimum_required(VERSION 3.25)
project(semiactive_capi_consumer LANGUAGES C CXX)

find_package(semiactive 0.1 REQUIRED)

set(EXAMPLE_SOURCE "" CACHE FILEPATH "The C control loop to build (semiactive's examples/c/ecu_loop.c)")
add_executable(consumer ${EXAMPLE_SOURCE})
set_target_properties(consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(consumer PRIVATE semiactive::capi m)
