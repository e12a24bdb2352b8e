# The configuration layer: TOML and JSON readers that build the settings of the real-time core.
semiactive_add_component(io DEPENDS semiactive_model semiactive_control tomlplusplus::tomlplusplus
                         nlohmann_json::nlohmann_json)
# Where an installed program finds the installed data, from its own folder (io::data_directory()).
target_compile_definitions(semiactive_io PRIVATE SEMIACTIVE_DATA_FROM_PROGRAM="${SEMIACTIVE_DATA_FROM_PROGRAM}")
