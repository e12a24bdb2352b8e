# Every control law by name: the real-time ones and the offline optimal-mpc (IPOPT when built with it).
semiactive_add_component(catalogue DEPENDS semiactive_realtime_catalogue semiactive_optimal)
