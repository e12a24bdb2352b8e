# The Python module `semiactive`: a pybind11 extension (semiactive._core, python/bindings/*.cpp, thin calls
# of the library) and the pure-Python package around it (python/semiactive/*.py), assembled in
# build/python/semiactive/ so that PYTHONPATH=build/python imports it from the build tree.
#
# The interpreter: the Debian one, whose dist-packages hold numpy, pandas, dask (python3-*); a pyenv shim
# first on PATH would find none of them. Override with -DPython_EXECUTABLE=...
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the semiactive module")
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

set(SEMIACTIVE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/*.cpp)
# NO_EXTRAS: no link-time optimisation (the library archives are not LTO objects; LTO only slows the link).
pybind11_add_module(semiactive_python NO_EXTRAS ${binding_sources})
target_link_libraries(semiactive_python PRIVATE semiactive semiactive_options nlohmann_json::nlohmann_json)
set_target_properties(semiactive_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${SEMIACTIVE_PYTHON_DIR}/semiactive)

# The pure-Python files, copied next to the extension at build time.
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/semiactive/*.py)
set(package_outputs)
foreach(source IN LISTS package_sources)
  get_filename_component(name ${source} NAME)
  set(output ${SEMIACTIVE_PYTHON_DIR}/semiactive/${name})
  add_custom_command(OUTPUT ${output} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${output}
                     DEPENDS ${source} COMMENT "Copying semiactive/${name}")
  list(APPEND package_outputs ${output})
endforeach()
add_custom_target(semiactive_python_package ALL DEPENDS ${package_outputs})
add_dependencies(semiactive_python semiactive_python_package)

# SEMIACTIVE_PYTHON_INSTALL_DIR (the top-level CMakeLists.txt): where `cmake --install` puts the package.
install(TARGETS semiactive_python LIBRARY DESTINATION ${SEMIACTIVE_PYTHON_INSTALL_DIR}/semiactive)
install(FILES ${package_sources} DESTINATION ${SEMIACTIVE_PYTHON_INSTALL_DIR}/semiactive)
# Where the installed module finds the shipped data, from its own folder (semiactive/_install.py): the
# installed package gets the path to share/semiactive/data of its prefix, the build tree's none (its
# library falls back on the source tree's data/).
file(RELATIVE_PATH data_from_module ${CMAKE_INSTALL_PREFIX}/${SEMIACTIVE_PYTHON_INSTALL_DIR}/semiactive
     ${CMAKE_INSTALL_PREFIX}/${SEMIACTIVE_DATA_INSTALL_DIR})
set(SEMIACTIVE_DATA_FROM_MODULE "\"${data_from_module}\"")
configure_file(install_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/installed/_install.py @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/installed/_install.py
        DESTINATION ${SEMIACTIVE_PYTHON_INSTALL_DIR}/semiactive)
set(SEMIACTIVE_DATA_FROM_MODULE None)
configure_file(install_paths.py.in ${SEMIACTIVE_PYTHON_DIR}/semiactive/_install.py @ONLY)

if(SEMIACTIVE_BUILD_TESTS)
  # The module's suite (python/tests), run by pytest on the interpreter the module was built for.
  add_test(NAME Python.semiactive
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(Python.semiactive PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${SEMIACTIVE_PYTHON_DIR};SEMIACTIVE_DATA_DIR=${PROJECT_SOURCE_DIR}/data;SEMIACTIVE_CLI=${PROJECT_BINARY_DIR}/bin/semiactive")
endif()
