# The FMPC solver of linear MPC QPs (ocp-qp/1), knows nothing of cars.
# write_ocp_qp goes through the one atomic writer (files), which the ocp-qp/1 target takes with it when
# the format's reading and writing leave the solver.
semiactive_add_component(solver DEPENDS nlohmann_json::nlohmann_json PRIVATE_DEPENDS semiactive_files)
