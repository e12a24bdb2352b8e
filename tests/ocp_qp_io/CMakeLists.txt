semiactive_add_test(ocp_qp_json_test SOURCES ocp_qp_json_test.cpp LIBS semiactive_ocp_qp_io)
# The random problems of the solver's tests.
target_include_directories(ocp_qp_json_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/solver)
