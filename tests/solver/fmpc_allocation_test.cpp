#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "random_ocp_qp.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::solver {
namespace {

// Built with EIGEN_RUNTIME_NO_MALLOC and assertions on: any Eigen heap allocation inside solve() aborts;
// the global counter catches operator new.
TEST(FmpcSolver, SolveDoesNotAllocate) {
  for (FmpcMode mode : {FmpcMode::RealTime, FmpcMode::Accurate}) {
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
      EXPECT_EQ(solver.solve(qp, warm).status, SolverStatus::InvalidData);
      EXPECT_EQ(counter.allocations(), 0u) << "mode " << to_string(mode) << " nx " << nx;
    }
  }
}

}  // namespace
}  // namespace semiactive::solver
