# The laws are built by name (catalogue) from TOML tables, as the scenarios build them.
set(control_libs semiactive_control semiactive_catalogue semiactive_io semiactive_test_support)
semiactive_add_test(classic_laws_test SOURCES classic_laws_test.cpp LIBS ${control_libs})
semiactive_add_test(mpc_prediction_model_test SOURCES mpc_prediction_model_test.cpp LIBS ${control_libs})
semiactive_add_test(lpv_mpc_test SOURCES lpv_mpc_test.cpp LIBS ${control_libs})
semiactive_add_test(damper_prediction_test SOURCES damper_prediction_test.cpp LIBS ${control_libs})
semiactive_add_test(lpv_mpc_preview_test SOURCES lpv_mpc_preview_test.cpp LIBS ${control_libs})
semiactive_add_test(mpc_qp_solver_test SOURCES mpc_qp_solver_test.cpp LIBS ${control_libs})
semiactive_add_test(nonlinear_mpc_test SOURCES nonlinear_mpc_test.cpp LIBS ${control_libs})
