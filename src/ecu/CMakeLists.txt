# The real-time control unit (estimator, then law), its packets, its UDP link and the ECU's server loop:
# the real-time core's types only.
semiactive_add_component(ecu DEPENDS semiactive_model semiactive_observer semiactive_control
                         nlohmann_json::nlohmann_json)
