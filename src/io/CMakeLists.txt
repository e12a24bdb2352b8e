# The configuration layer: TOML and JSON readers that build the settings of the real-time core.
semiactive_add_component(io DEPENDS semiactive_model semiactive_control tomlplusplus::tomlplusplus
                         nlohmann_json::nlohmann_json)
