# The controller side of a configuration (sensors, estimator, the laws' tables) read once for the
# simulator and the C interface; the online estimator and the ECU's control unit built from it. CSDP comes
# with observer_design: a gain observer without a gain file is designed at start-up.
semiactive_add_component(control_setup DEPENDS semiactive_io semiactive_observer semiactive_observer_design
                         semiactive_realtime_catalogue semiactive_ecu)
