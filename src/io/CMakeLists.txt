# The configuration layer: TOML and JSON readers that build the settings of the real-time core, and the
# writers of what the core records (QP dumps, the ECU link's counters).
semiactive_add_component(io DEPENDS semiactive_model semiactive_control semiactive_ecu_link
                         tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                         PRIVATE_DEPENDS semiactive_files semiactive_ocp_qp_io)
# Where an installed program finds the installed data, from its own folder (io::data_directory()).
target_compile_definitions(semiactive_io PRIVATE SEMIACTIVE_DATA_FROM_PROGRAM="${SEMIACTIVE_DATA_FROM_PROGRAM}")
