# The real-time control laws by name, built from their TOML tables: what an ECU can run.
semiactive_add_component(realtime_catalogue DEPENDS semiactive_control semiactive_io)
