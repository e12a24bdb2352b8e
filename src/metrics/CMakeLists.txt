# The indices of a run, computed from its logs (no simulator needed).
semiactive_add_component(metrics DEPENDS semiactive_model semiactive_files nlohmann_json::nlohmann_json)
