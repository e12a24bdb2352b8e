# Installs the build tree into a fresh prefix and runs the installed program from a folder outside the
# source tree, without SEMIACTIVE_DATA_DIR: it must read the data installed with it (share/semiactive/data:
# the default vehicle, every shipped scenario, an observer's gain file) and not the source tree's.
#   cmake -DBUILD_DIR=<semiactive build> -DWORK_DIR=<scratch> -P installed_program.cmake
foreach(var IN ITEMS BUILD_DIR WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "installed_program.cmake: -D${var}=... missing")
  endif()
endforeach()

if(NOT DEFINED PYTHON_INSTALL_DIR)  # SEMIACTIVE_PYTHON_INSTALL_DIR of the build
  set(PYTHON_INSTALL_DIR lib/python3/dist-packages)
endif()
set(prefix ${WORK_DIR}/prefix)
set(run_dir ${WORK_DIR}/run)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${run_dir})
unset(ENV{SEMIACTIVE_DATA_DIR})

# Runs the installed program in run_dir; its standard output in program_output.
function(run_program)
  execute_process(COMMAND ${prefix}/bin/semiactive ${ARGN} WORKING_DIRECTORY ${run_dir} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the installed program failed (${rc}): semiactive ${ARGN}\n${out}\n${err}")
  endif()
  set(program_output "${out}" PARENT_SCOPE)
  set(program_errors "${err}" PARENT_SCOPE)
endfunction()

execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} RESULT_VARIABLE rc
                OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}): ${err}")
endif()
# The program finds its data from its own path, symbolic links resolved.
file(REAL_PATH ${prefix}/share/semiactive/data data)
foreach(file IN ITEMS vehicles/sedan.toml scenarios/iso-c-50kmh-payload.toml study/study.toml
                      observers/sedan_slides_lambda1.json ../python/study_report.py ../python/report_study.py
                      ../python/report_figures.py ../python/report_document.py ../python/sweep_fronts.py)
  if(NOT EXISTS ${data}/${file})
    message(FATAL_ERROR "the install tree has no ${data}/${file}")
  endif()
endforeach()

# The default vehicle is the installed one.
run_program(model)
string(FIND "${program_output}" "(${data}/vehicles/sedan.toml)" at)
if(at EQUAL -1)
  message(FATAL_ERROR "`semiactive model` did not read ${data}/vehicles/sedan.toml:\n${program_output}")
endif()

# Every shipped scenario is listed from the installed folder and reads (its vehicle found beside it).
run_program(list)
string(FIND "${program_output}" "Scenarios (${data}/scenarios):" at)
if(at EQUAL -1)
  message(FATAL_ERROR "`semiactive list` did not list ${data}/scenarios:\n${program_output}")
endif()
if(program_output MATCHES "\\(invalid")
  message(FATAL_ERROR "a shipped scenario does not read from the install tree:\n${program_output}")
endif()

# One closed-loop run on a shipped scenario with an observer, its files written in the working folder.
run_program(simulate --scenario ${data}/scenarios/iso-c-50kmh-payload.toml --controller sh-add --out out)
if(NOT EXISTS ${run_dir}/out/sh-add.json OR NOT EXISTS ${run_dir}/out/sh-add.csv)
  message(FATAL_ERROR "`semiactive simulate` wrote no sh-add.json/.csv in ${run_dir}/out:\n${program_output}")
endif()
message(STATUS "installed program: ${program_output}")

# A sweep on Dask: the installed program's driver imports the Python module installed with it (a
# LocalCluster of one worker, two runs of a fifth of a second).
file(WRITE ${run_dir}/tiny.toml "[sweep]\nname = \"tiny\"\nscenarios = [\"${data}/scenarios/slides-bumps.toml\"]\n"
                                "controllers = [\"passive\", \"skyhook\"]\n\n[grid]\n\"scenario.duration\" = [0.2]\n")
run_program(sweep --config tiny.toml --out tiny --executor dask --jobs 1)
file(REAL_PATH ${prefix}/${PYTHON_INSTALL_DIR} installed_module)
string(FIND "${program_errors}" "(module semiactive from ${installed_module})" at)
if(at EQUAL -1)
  message(FATAL_ERROR "the installed program's Dask sweep did not import ${installed_module}:\n${program_errors}")
endif()
file(STRINGS ${run_dir}/tiny/results.csv rows)
list(LENGTH rows count)
if(NOT count EQUAL 3)
  message(FATAL_ERROR "the installed program's Dask sweep wrote ${count} lines, not a header and 2 runs:\n"
                      "${program_output}")
endif()

# The installed Python module reads the data installed with it too, without SEMIACTIVE_DATA_DIR: the
# default vehicle of semiactive.controllers() is the installed one (semiactive/_install.py).
if(NOT DEFINED PYTHON)
  set(PYTHON /usr/bin/python3)
endif()
set(module_dir ${prefix}/${PYTHON_INSTALL_DIR})
if(NOT EXISTS ${module_dir}/semiactive/__init__.py OR NOT EXISTS ${module_dir}/semiactive/_install.py)
  message(FATAL_ERROR "the install tree has no Python module in ${module_dir}/semiactive")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=SEMIACTIVE_DATA_DIR PYTHONPATH=${module_dir}
                        ${PYTHON} -c "import os, semiactive; semiactive.controllers(); print(os.environ['SEMIACTIVE_DATA_DIR'])"
                WORKING_DIRECTORY ${run_dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the installed Python module failed (${rc}):\n${out}\n${err}")
endif()
file(REAL_PATH "${out}" module_data)
if(NOT module_data STREQUAL data)
  message(FATAL_ERROR "the installed Python module reads ${module_data}, not the installed ${data}")
endif()

