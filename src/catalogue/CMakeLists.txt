# Every control law by name, built from its TOML table.
semiactive_add_component(catalogue DEPENDS semiactive_control semiactive_io semiactive_optimal)
