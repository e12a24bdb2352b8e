semiactive_add_component(sweep DEPENDS semiactive_run semiactive_sim semiactive_metrics semiactive_catalogue
                         nlohmann_json::nlohmann_json)
