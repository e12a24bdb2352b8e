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
# The libFuzzer harnesses of the readers (fuzz/): clang compiles them and the readers' sources (coverage,
# AddressSanitizer, UBSan), linked with the libraries built here; a bounded run of each is a test. Left out,
# with a note, when no clang++ with libFuzzer is found.
option(SEMIACTIVE_FUZZ "Build the libFuzzer programs of the readers with clang and run them in the tests" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus 3 REQUIRED)
find_package(PkgConfig REQUIRED)

# The back ends of two offline tools, optional: found automatically, OFF builds without them and the
# features that need them say so when asked for (optimal::optimal_mpc_available(),
# observer::lmi_design_available()). CI (make test) asks for both.
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
option(SEMIACTIVE_WITH_IPOPT "optimal-mpc, the non-convex optimal MPC (IPOPT: Debian coinor-libipopt-dev)"
       ${IPOPT_FOUND})
if(SEMIACTIVE_WITH_IPOPT AND NOT IPOPT_FOUND)
  message(FATAL_ERROR "SEMIACTIVE_WITH_IPOPT is ON but pkg-config finds no ipopt (Debian coinor-libipopt-dev)")
endif()
# CSDP (Debian libsdp-dev) solves the observer's LMIs; it is a C library that needs LAPACK/BLAS.
find_path(CSDP_INCLUDE_DIR csdp/declarations.h)
find_library(CSDP_LIBRARY sdp)
find_package(LAPACK QUIET)
set(csdp_found OFF)
if(CSDP_INCLUDE_DIR AND CSDP_LIBRARY AND LAPACK_FOUND)
  set(csdp_found ON)
endif()
option(SEMIACTIVE_WITH_CSDP "The observer's LMI design (CSDP and LAPACK: Debian libsdp-dev)" ${csdp_found})
if(SEMIACTIVE_WITH_CSDP AND NOT csdp_found)
  message(FATAL_ERROR "SEMIACTIVE_WITH_CSDP is ON but CSDP (csdp/declarations.h, libsdp) or LAPACK is missing "
                      "(Debian libsdp-dev)")
endif()
message(STATUS "semiactive: IPOPT ${SEMIACTIVE_WITH_IPOPT}, CSDP ${SEMIACTIVE_WITH_CSDP}")

include(GNUInstallDirs)
# The shipped data, installed in share/semiactive/data: an installed program finds it at this path from
# its own folder (io::data_directory()), the same for any prefix given to `cmake --install`.
set(SEMIACTIVE_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/semiactive/data)
file(RELATIVE_PATH SEMIACTIVE_DATA_FROM_PROGRAM ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/semiactive/data)
# The Python module's install folder (relative to the prefix); the installed program's Dask driver
# imports the module from there, found the same way from the program's folder.
set(SEMIACTIVE_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `cmake --install` puts the semiactive package (relative to the prefix)")
file(RELATIVE_PATH SEMIACTIVE_PYTHON_FROM_PROGRAM ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${SEMIACTIVE_PYTHON_INSTALL_DIR})

include(cmake/semiactive_helpers.cmake)

# The real-time kernels (Riccati factorisations, Cholesky of the condensed Hessian) are small dense
# linear algebra, whose time wide SIMD and FMA shorten. Every translation unit must get the same flag
# (Eigen's fixed-size types change alignment with the vector width), hence a directory-wide option.
# An ECU build sets its own target (-mcpu=...) with SEMIACTIVE_NATIVE=OFF. AVX-512 is used where the
# machine has it, as it shortens an FMPC solve and the simulator against AVX2 (BENCHMARKS.md, the two
# sections named "AVX-512"). GCC 12's AVX-512 headers then give false warnings inside Eigen, silenced at
# their source by a force-included header (cmake/gcc12_avx512_warnings.hpp).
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

# Every target of the project gets these warnings; the code is kept clean of them. Installed as
# semiactive::options, it hands a user the C++ standard, the include folder and the vector width the
# libraries were compiled for (Eigen's fixed-size types must agree on it), not the warnings.
add_library(semiactive_options INTERFACE)
set_target_properties(semiactive_options PROPERTIES EXPORT_NAME options)
target_compile_features(semiactive_options INTERFACE cxx_std_20)
target_compile_options(semiactive_options INTERFACE
                       $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor>)
if(SEMIACTIVE_NATIVE)
  target_compile_options(semiactive_options INTERFACE $<INSTALL_INTERFACE:-march=native>)
endif()
target_include_directories(semiactive_options INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(semiactive_options INTERFACE
                           $<BUILD_INTERFACE:SEMIACTIVE_DATA_DIR="${PROJECT_SOURCE_DIR}/data">)

# One library per component (src/<component>/CMakeLists.txt), in layers, each using only those before it
# (docs/architecture.md):
#   real-time core (Eigen): model, solver, control (the real-time laws), observer (the online estimators),
#   ecu (the control unit and its packets);
#   files: the one atomic writer (the lowest layer that writes files; the standard library only);
#   ecu_link: the ECU's UDP socket and server loop, above the control unit;
#   ocp_qp_io: the solver's problems as ocp-qp/1 (JSON) files, above the solver;
#   configuration: io (TOML and JSON readers that build the core's settings, and the writers of what the
#   core records: QP dumps, the link's counters), realtime_catalogue (the real-time laws by name);
#   offline tools: optimal (optimal-mpc, IPOPT), observer_design (LMI and Riccati design, gain files,
#   CSDP), control_setup (the controller side of a file, the estimator and the ECU's unit built from it),
#   catalogue (every law by name), metrics (the indices of a run's logs);
#   simulator: road, damper, plant, sim (scenario and closed loop);
#   applications: run (one closed-loop run and its files), limit (the clairvoyant optimum), sweep, study,
#   hil (the bench and the unit of a scenario), capi (the C interface).
set(SEMIACTIVE_COMPONENTS files model solver ocp_qp_io control observer ecu ecu_link io realtime_catalogue optimal observer_design
                          control_setup catalogue metrics road damper plant sim run limit sweep study hil capi)
add_library(semiactive INTERFACE)
set_target_properties(semiactive PROPERTIES EXPORT_NAME semiactive)
foreach(component IN LISTS SEMIACTIVE_COMPONENTS)
  add_subdirectory(src/${component})
  target_link_libraries(semiactive INTERFACE semiactive_${component})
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
add_subdirectory(matlab)

# After the tests: the module's pytest suite is registered with ctest.
if(SEMIACTIVE_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SEMIACTIVE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# `cmake --install`: headers, libraries, the program, its data and the CMake package semiactive (find_package:
# targets semiactive::<component> and semiactive::semiactive, cmake/semiactiveConfig.cmake.in).
include(CMakePackageConfigHelpers)
set(SEMIACTIVE_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/semiactive)
install(DIRECTORY include/semiactive DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS semiactive semiactive_options EXPORT semiactiveTargets)
install(TARGETS semiactive_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The data the program reads by default (vehicles, scenarios, observer gains, studies, sweeps) and, beside
# it, the report scripts `semiactive study` and `semiactive sweep --plot` run (python_support.cpp).
install(DIRECTORY data/ DESTINATION ${SEMIACTIVE_DATA_INSTALL_DIR})
file(GLOB report_scripts CONFIGURE_DEPENDS python/study_report.py python/report_*.py python/sweep_fronts.py)
install(FILES ${report_scripts} DESTINATION ${CMAKE_INSTALL_DATADIR}/semiactive/python)
install(EXPORT semiactiveTargets NAMESPACE semiactive:: DESTINATION ${SEMIACTIVE_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/semiactiveConfig.cmake.in ${PROJECT_BINARY_DIR}/semiactiveConfig.cmake
                              INSTALL_DESTINATION ${SEMIACTIVE_CMAKE_INSTALL_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/semiactiveConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/semiactiveConfig.cmake ${PROJECT_BINARY_DIR}/semiactiveConfigVersion.cmake
        DESTINATION ${SEMIACTIVE_CMAKE_INSTALL_DIR})
