# The check of check_core_headers.cmake must fail when a core header includes I/O: a scratch include tree in
# WORK_DIR gets one clean header and one of each kind of offence, and the check must fail naming each.
#   cmake -DCHECK=<check_core_headers.cmake> -DWORK_DIR=<dir> -P this
cmake_minimum_required(VERSION 3.25)
set(include_dir ${WORK_DIR}/include)
file(REMOVE_RECURSE ${include_dir})
file(WRITE ${include_dir}/semiactive/control/clean.hpp "#pragma once\n#include <vector>\n#include \"semiactive/model/corner.hpp\"\n")
file(WRITE ${include_dir}/semiactive/control/files.hpp "#pragma once\n#include <fstream>\n")
file(WRITE ${include_dir}/semiactive/control/json.hpp "#pragma once\n  #  include <nlohmann/json.hpp>\n")
file(WRITE ${include_dir}/semiactive/control/toml.hpp "#pragma once\n#include <toml++/toml.hpp>\n")
file(WRITE ${include_dir}/semiactive/control/socket.hpp "#pragma once\n#include <netinet/in.h>\n")
file(WRITE ${include_dir}/semiactive/control/above.hpp "#pragma once\n#include \"semiactive/io/toml_table.hpp\"\n")
file(WRITE ${include_dir}/semiactive/control/excused.hpp "#pragma once\n#include <fstream>\n")
execute_process(COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${include_dir} -DFOLDERS=control "-DCORE=model;control"
                        -DEXCEPTIONS=semiactive/control/excused.hpp -P ${CHECK}
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(result EQUAL 0)
  message(FATAL_ERROR "the check passed headers that include I/O:\n${out}${err}")
endif()
foreach(expected "control/files.hpp: #include fstream" "control/json.hpp: #include nlohmann/json.hpp"
                 "control/toml.hpp: #include toml++/toml.hpp" "control/socket.hpp: #include netinet/in.h"
                 "control/above.hpp: #include semiactive/io/toml_table.hpp")
  string(FIND "${err}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the check's message does not name '${expected}':\n${err}")
  endif()
endforeach()
foreach(unexpected "clean.hpp" "excused.hpp")
  string(FIND "${err}" "${unexpected}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the check names '${unexpected}', which it must accept:\n${err}")
  endif()
endforeach()
message(STATUS "check_core_headers fails on each kind of offence and names it")
