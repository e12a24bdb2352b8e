# Solver tests: mathematics (KKT, agreement with IPOPT), warm start, bad data, allocations, ocp-qp/1 files.
# The tests that check optimality against IPOPT need it (SEMIACTIVE_WITH_IPOPT).
if(SEMIACTIVE_WITH_IPOPT)
  add_library(semiactive_solver_test_reference STATIC ipopt_reference.cpp)
  target_link_libraries(semiactive_solver_test_reference PUBLIC semiactive_options semiactive_solver PkgConfig::IPOPT)

  semiactive_add_test(fmpc_solver_test SOURCES fmpc_solver_test.cpp
                      LIBS semiactive_solver semiactive_solver_test_reference)
  semiactive_add_test(fmpc_corpus_test SOURCES fmpc_corpus_test.cpp
                      LIBS semiactive_solver semiactive_solver_test_reference)
  semiactive_add_test(fmpc_general_rows_test SOURCES fmpc_general_rows_test.cpp
                      LIBS semiactive_solver semiactive_solver_test_reference)
endif()
semiactive_add_test(ocp_qp_json_test SOURCES ocp_qp_json_test.cpp LIBS semiactive_solver)

# The allocation test compiles the solver sources itself with Eigen's run-time no-malloc check (asserts on),
# in addition to counting global operator new calls.
file(GLOB solver_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/solver/*.cpp)
semiactive_add_test(fmpc_allocation_test SOURCES fmpc_allocation_test.cpp ${solver_sources}
                    LIBS nlohmann_json::nlohmann_json Eigen3::Eigen semiactive_files semiactive_test_support)
target_compile_definitions(fmpc_allocation_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(fmpc_allocation_test PRIVATE -UNDEBUG)
target_include_directories(fmpc_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/src/solver)

# Internal pieces of the solver (headers in src/solver), checked on their own.
semiactive_add_test(riccati_recursion_test SOURCES riccati_recursion_test.cpp LIBS semiactive_solver)
target_include_directories(riccati_recursion_test PRIVATE ${PROJECT_SOURCE_DIR}/src/solver)
semiactive_add_test(stage_hessian_check_test SOURCES stage_hessian_check_test.cpp LIBS semiactive_solver)
target_include_directories(stage_hessian_check_test PRIVATE ${PROJECT_SOURCE_DIR}/src/solver)
semiactive_add_test(ruiz_equilibration_test SOURCES ruiz_equilibration_test.cpp LIBS semiactive_solver)
target_include_directories(ruiz_equilibration_test PRIVATE ${PROJECT_SOURCE_DIR}/src/solver)
semiactive_add_test(condensed_riccati_test SOURCES condensed_riccati_test.cpp LIBS semiactive_solver)
target_include_directories(condensed_riccati_test PRIVATE ${PROJECT_SOURCE_DIR}/src/solver)
semiactive_add_test(fmpc_status_test SOURCES fmpc_status_test.cpp LIBS semiactive_solver)
