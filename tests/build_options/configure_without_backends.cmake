# Configures semiactive afresh with SEMIACTIVE_WITH_IPOPT=OFF and SEMIACTIVE_WITH_CSDP=OFF in a scratch
# folder and reads what it generated: the configuration says it builds without them, and no target links
# IPOPT, CSDP or LAPACK (the link lines CMake wrote). Building that configuration's two back-end libraries
# is left to without_backends_test, which compiles their sources with both back ends off.
#   cmake -DSOURCE_DIR=<semiactive> -DWORK_DIR=<scratch> -DGENERATOR=<g> -DCXX_COMPILER=<c++>
#         -P configure_without_backends.cmake
foreach(var IN ITEMS SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "configure_without_backends.cmake: -D${var}=... missing")
  endif()
endforeach()

set(build ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${build} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
                        -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DSEMIACTIVE_WITH_IPOPT=OFF -DSEMIACTIVE_WITH_CSDP=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring without IPOPT and CSDP failed (${rc}):\n${out}\n${err}")
endif()
if(NOT out MATCHES "semiactive: IPOPT OFF, CSDP OFF")
  message(FATAL_ERROR "the configuration did not say it builds without IPOPT and CSDP:\n${out}")
endif()

# The link lines (Makefiles: one link.txt per target; Ninja: build.ninja).
file(GLOB_RECURSE link_files ${build}/*/link.txt)
if(NOT link_files)
  set(link_files ${build}/build.ninja)
endif()
set(targets 0)
foreach(f IN LISTS link_files)
  file(READ ${f} text)
  string(TOLOWER "${text}" text)
  foreach(forbidden IN ITEMS ipopt libsdp lapack)
    if(text MATCHES "${forbidden}")
      message(FATAL_ERROR "a target of the configuration without IPOPT and CSDP links '${forbidden}': ${f}")
    endif()
  endforeach()
  math(EXPR targets "${targets} + 1")
endforeach()
if(NOT EXISTS ${build}/tests/build_options/CMakeFiles/without_backends_test.dir)
  message(FATAL_ERROR "the configuration without IPOPT and CSDP has no without_backends_test")
endif()
message(STATUS "configured without IPOPT and CSDP: ${targets} link lines, none with IPOPT, CSDP or LAPACK")
