# The FMPC solver of linear MPC QPs (ocp-qp/1), knows nothing of cars.
semiactive_add_component(solver)
