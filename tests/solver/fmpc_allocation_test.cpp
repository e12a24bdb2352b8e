#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "random_ocp_qp.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::solver {
namespace {

// Built with EIGEN_RUNTIME_NO_MALLOC and assertions on: any Eigen heap allocation inside solve() aborts;
// the global counter catches operator new.
TEST(FmpcSolver, SolveDoesNotAllocate) {
  for (SolveMode mode : {SolveMode::real_time, SolveMode::accurate}) {
    for (Eigen::Index nx : {3, 14, 18}) {
      const QpDimensions d{10, nx, 4};
      OcpQp qp = testing::random_ocp_qp(d, 3);
      FmpcSettings settings;
      settings.mode = mode;
      FmpcSolver solver(d, settings);
      OcpQpSolution warm(d);
      solver.solve(qp);          // first solve outside the counter: nothing is lazily allocated anyway
      warm = solver.solution();  // sized copy made at set-up
      semiactive::testing::AllocationCounter counter;
      for (int step = 0; step < 5; ++step) {
        qp.x0 = warm.x[1];  // in-place data update as in closed loop
        qp.B[0].col(1) *= 1.01;
        qp.Q[2] *= 1.001;          // a changed weight: the convexity check and the rescaling run again
        warm = solver.solution();  // same sizes: no allocation
        warm.shift();
        const FmpcInfo info = solver.solve(qp, warm);
        EXPECT_TRUE(has_solution(info.status));
      }
      qp.A[1](0, 0) = std::numeric_limits<double>::quiet_NaN();
      EXPECT_EQ(solver.solve(qp, warm).status, SolverStatus::invalid_data);
      EXPECT_EQ(counter.allocations(), 0u) << "mode " << to_string(mode) << " nx " << nx;
    }
  }
}

// The same with general rows (a travel of x and a force of [x; u] per stage, a terminal row), whose data the
// caller rewrites in place and says so.
TEST(FmpcSolver, SolveWithGeneralRowsDoesNotAllocate) {
  for (SolveMode mode : {SolveMode::real_time, SolveMode::accurate}) {
    for (Eigen::Index nx : {3, 14}) {
      const QpDimensions box{10, nx, 4};
      const OcpQp base = testing::random_ocp_qp(box, 5);
      OcpQp qp = testing::with_rows(base, 2, 1);
      const QpDimensions d = qp.dims;
      for (std::size_t k = 0; k <= 10; ++k) {
        qp.C[k](0, 0) = 1.0;
        qp.C[k](0, 1) = -1.0;
        qp.lg[k][0] = -3.0;
        qp.ug[k][0] = 3.0;
        if (k == 10) break;
        qp.C[k](1, 2) = 0.5;
        qp.D[k](1, 0) = 1.0;
        qp.ug[k][1] = 2.0;
      }
      FmpcSettings settings;
      settings.mode = mode;
      FmpcSolver solver(d, settings);
      OcpQpSolution warm(d);
      solver.solve(qp);
      warm = solver.solution();
      MatrixChanges changed = MatrixChanges::none();
      changed.B = changed.D = true;
      semiactive::testing::AllocationCounter counter;
      for (int step = 0; step < 5; ++step) {
        qp.x0 = warm.x[1];
        qp.B[0].col(1) *= 1.01;
        qp.D[3](1, 0) *= 1.02;
        qp.ug[2][1] = 1.5 + 0.1 * step;
        warm = solver.solution();
        warm.shift();
        const FmpcInfo info = solver.solve(qp, warm, changed);
        EXPECT_TRUE(has_solution(info.status)) << to_string(info.status);
      }
      EXPECT_EQ(counter.allocations(), 0u) << "mode " << to_string(mode) << " nx " << nx;
    }
  }
}

}  // namespace
}  // namespace semiactive::solver
