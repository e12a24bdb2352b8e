# Above the simulator: the bench side of a hardware-in-the-loop run (the simulated car against an ECU over
# UDP) and the ECU's unit a scenario file describes.
semiactive_add_component(hil DEPENDS semiactive_ecu semiactive_ecu_link semiactive_sim semiactive_catalogue semiactive_control_setup
                         semiactive_metrics nlohmann_json::nlohmann_json)
