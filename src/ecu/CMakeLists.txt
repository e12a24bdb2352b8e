semiactive_add_component(ecu DEPENDS semiactive_model semiactive_observer semiactive_control semiactive_catalogue
                         semiactive_sim semiactive_metrics nlohmann_json::nlohmann_json)
