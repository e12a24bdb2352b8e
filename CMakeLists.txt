cmake_minimum_required(VERSION 3.25)
project(semiactive VERSION 0.1.0 DESCRIPTION "Real-time LPV MPC of the semi-active dampers of a full car" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SEMIACTIVE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEMIACTIVE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SEMIACTIVE_NATIVE "Compile for the CPU of the build machine (-march=native: AVX2/FMA where it has them); OFF for a portable binary" ON)
option(SEMIACTIVE_BUILD_PYTHON "Build the Python module `semiactive` (pybind11) into build/python" ON)
option(SEMIACTIVE_SKIP_INCOMPLETE "Development only: skip tests whose source files do not exist yet" OFF)
# The libFuzzer harnesses of the readers (fuzz/): clang only; the readers' sources are instrumented for
# coverage with AddressSanitizer and UBSan (fuzz/CMakeLists.txt). `make fuzz` configures its own build folder.
option(SEMIACTIVE_FUZZ "Build the libFuzzer programs (clang)" OFF)
if(SEMIACTIVE_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SEMIACTIVE_FUZZ needs clang (libFuzzer), the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

include(cmake/semiactive_helpers.cmake)

# The real-time kernels (Riccati factorisations, Cholesky of the condensed Hessian) are small dense
# linear algebra: wide SIMD and FMA roughly halve their time. Every translation unit must get the same
# flag (Eigen's fixed-size types change alignment with the vector width), hence a directory-wide option.
# An ECU build sets its own target (-mcpu=...) with SEMIACTIVE_NATIVE=OFF. AVX-512 is used where the
# machine has it: measured on the 2-core Zen 5 VM (BENCHMARKS.md), it takes 13 % off an FMPC solve and
# 30 % off the simulator against AVX2. GCC 12's AVX-512 headers then give false warnings inside Eigen,
# silenced at their source by a force-included header (cmake/gcc12_avx512_warnings.hpp).
if(SEMIACTIVE_NATIVE)
  add_compile_options(-march=native)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS -march=native)
  check_cxx_source_compiles("
    #ifndef __AVX512F__
    #error no AVX-512
    #endif
    int main() { return 0; }" SEMIACTIVE_NATIVE_AVX512)
  unset(CMAKE_REQUIRED_FLAGS)
  if(SEMIACTIVE_NATIVE_AVX512 AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:SHELL:-include ${PROJECT_SOURCE_DIR}/cmake/gcc12_avx512_warnings.hpp>")
  endif()
endif()

# Every target of the project gets these warnings; the code is kept clean of them.
add_library(semiactive_options INTERFACE)
target_compile_options(semiactive_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
target_include_directories(semiactive_options INTERFACE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(semiactive_options INTERFACE SEMIACTIVE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# One library per component (src/<component>/CMakeLists.txt), the pipeline in data-flow order.
set(SEMIACTIVE_COMPONENTS model io road damper plant solver observer control sim metrics run sweep study ecu capi report)
add_library(semiactive INTERFACE)
foreach(component IN LISTS SEMIACTIVE_COMPONENTS)
  if(EXISTS ${PROJECT_SOURCE_DIR}/src/${component}/CMakeLists.txt)
    add_subdirectory(src/${component})
    target_link_libraries(semiactive INTERFACE semiactive_${component})
  endif()
endforeach()

add_subdirectory(apps)

if(SEMIACTIVE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
add_subdirectory(examples)

# After the tests: the module's pytest suite is registered with ctest.
if(SEMIACTIVE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SEMIACTIVE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
