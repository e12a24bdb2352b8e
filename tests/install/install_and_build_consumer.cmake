# Installs the build tree into a fresh prefix, configures and builds a consumer project against it
# (find_package(semiactive)), runs the consumer, and checks the consumer's link line: it must hold
# EXPECTED and none of FORBIDDEN (the libraries the target it links must not bring).
#   cmake -DBUILD_DIR=<semiactive build> -DCONSUMER_DIR=<source> -DWORK_DIR=<scratch> -DGENERATOR=<g>
#         -DCXX_COMPILER=<c++> -DLINKED=<the target it links> -DEXPECTED=<a library>
#         "-DFORBIDDEN=<a;b;...>" ["-DCONSUMER_OPTIONS=<-D...;...>"] ["-DCONSUMER_ARGS=<arg;...>"]
#         -P install_and_build_consumer.cmake
foreach(var IN ITEMS BUILD_DIR CONSUMER_DIR WORK_DIR GENERATOR CXX_COMPILER LINKED EXPECTED FORBIDDEN)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_and_build_consumer.cmake: -D${var}=... missing")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file IN ITEMS lib/cmake/semiactive/semiactiveConfig.cmake lib/cmake/semiactive/semiactiveConfigVersion.cmake
                      include/semiactive/control/lpv_mpc.hpp include/semiactive/semiactive.h)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install tree has no ${file}")
  endif()
endforeach()

run(${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${consumer_build} -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix} ${CONSUMER_OPTIONS})
run(${CMAKE_COMMAND} --build ${consumer_build})
run(${consumer_build}/consumer ${CONSUMER_ARGS})
message(STATUS "consumer: ${run_output}")

# The link line the generator wrote (Makefiles: link.txt; Ninja: build.ninja).
file(GLOB_RECURSE link_files ${consumer_build}/CMakeFiles/consumer.dir/link.txt)
if(NOT link_files)
  set(link_files ${consumer_build}/build.ninja)
endif()
set(link_line "")
foreach(f IN LISTS link_files)
  file(READ ${f} text)
  string(APPEND link_line "${text}")
endforeach()
message(STATUS "consumer link line: ${link_line}")
string(TOLOWER "${link_line}" lower)
if(NOT lower MATCHES "${EXPECTED}")
  message(FATAL_ERROR "the consumer's link line has no '${EXPECTED}': ${link_line}")
endif()
foreach(forbidden IN LISTS FORBIDDEN)
  if(lower MATCHES "${forbidden}")
    message(FATAL_ERROR "linking ${LINKED} brings '${forbidden}' into the consumer: ${link_line}")
  endif()
endforeach()
# The package's targets do not hand toml++ to the core: no core target lists it.
file(READ ${prefix}/lib/cmake/semiactive/semiactiveTargets.cmake targets)
foreach(core IN ITEMS model solver control observer ecu)
  string(REGEX MATCH "set_target_properties\\(semiactive::${core} PROPERTIES[^)]*\\)" block "${targets}")
  if(NOT block)
    message(FATAL_ERROR "the package has no target semiactive::${core}")
  endif()
  if(block MATCHES "toml|IPOPT|sdp")
    message(FATAL_ERROR "semiactive::${core} hands on a dependency of the configuration or offline layers: ${block}")
  endif()
endforeach()
