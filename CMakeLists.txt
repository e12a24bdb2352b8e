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
option(SEMIACTIVE_SKIP_INCOMPLETE "Development only: skip tests whose source files do not exist yet" OFF)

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
# An ECU build sets its own target (-mcpu=...) with SEMIACTIVE_NATIVE=OFF. AVX-512 is left out: the
# matrices are 4 to 40 wide (8-wide packets mostly leave remainders), and GCC 12's AVX-512 headers give
# false -Wmaybe-uninitialized warnings inside Eigen (GCC bug 105593).
if(SEMIACTIVE_NATIVE)
  add_compile_options(-march=native)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-mno-avx512f SEMIACTIVE_HAS_MNO_AVX512F)
  if(SEMIACTIVE_HAS_MNO_AVX512F)
    add_compile_options(-mno-avx512f)
  endif()
endif()

# Every target of the project gets these warnings; the code is kept clean of them.
add_library(semiactive_options INTERFACE)
target_compile_options(semiactive_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
target_include_directories(semiactive_options INTERFACE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(semiactive_options INTERFACE SEMIACTIVE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# One library per component (src/<component>/CMakeLists.txt), the pipeline in data-flow order.
set(SEMIACTIVE_COMPONENTS model io road damper plant solver observer control sim metrics report)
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

if(SEMIACTIVE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
