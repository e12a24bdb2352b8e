# The command-line program: one file per subcommand, apps/semiactive/<name>_command.cpp.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/semiactive/*.cpp)
add_executable(semiactive_cli ${app_sources})
set_target_properties(semiactive_cli PROPERTIES OUTPUT_NAME semiactive RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(semiactive_cli PRIVATE semiactive CLI11::CLI11 nlohmann_json::nlohmann_json)
# Where the Python module is built (python/CMakeLists.txt) and, from the program's folder, installed: the
# sweep's Dask driver imports it.
target_compile_definitions(semiactive_cli PRIVATE SEMIACTIVE_PYTHON_MODULE_DIR="${PROJECT_BINARY_DIR}/python"
                                                  SEMIACTIVE_PYTHON_FROM_PROGRAM="${SEMIACTIVE_PYTHON_FROM_PROGRAM}")
