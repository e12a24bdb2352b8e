// The convexity check of the stage Hessians: rank-deficient PSD accepted, indefinite rejected.
#include "stage_hessian_check.hpp"

#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "random_ocp_qp.hpp"

namespace semiactive::solver::detail {
namespace {

using Eigen::MatrixXd;

struct Stage {
  MatrixXd Q, S, R;
};

// [Q S'; S R] = M'M + diag(0, r I) with M of rank `rank` (rank-deficient Q when rank < nx).
Stage stage(Eigen::Index nx, Eigen::Index nu, Eigen::Index rank, unsigned seed) {
  std::mt19937 g(seed);
  const MatrixXd M = testing::random_matrix(g, rank, nx + nu);
  MatrixXd H = M.transpose() * M;
  H.bottomRightCorner(nu, nu).diagonal().array() += 0.5;
  return {H.topLeftCorner(nx, nx), H.bottomLeftCorner(nu, nx), H.bottomRightCorner(nu, nu)};
}

bool check(StageHessianCheck& c, const Stage& s) {
  return c.input_hessian_positive_definite(s.R.data(), s.R.rows()) &&
         c.stage_hessian_psd(s.Q.data(), s.Q.rows(), s.S.data(), s.S.rows());
}

TEST(StageHessianCheck, AcceptsRankDeficientPsdStageHessians) {
  for (Eigen::Index nx : {2, 6, 14, 18}) {
    StageHessianCheck c(nx, 4);
    for (Eigen::Index rank : {Eigen::Index{0}, Eigen::Index{1}, nx / 2, nx + 4}) {
      for (unsigned seed = 0; seed < 5; ++seed) {
        Stage s = stage(nx, 4, rank, seed);
        s.Q *= 1e4;  // badly scaled, as in the suspension
        s.S *= 1e2;
        EXPECT_TRUE(check(c, s)) << "nx " << nx << " rank " << rank;
      }
    }
    // Q with exact zero rows and columns (unweighted states), S = 0.
    Stage z{MatrixXd::Zero(nx, nx), MatrixXd::Zero(4, nx), MatrixXd::Identity(4, 4)};
    z.Q(0, 0) = 1.0;
    EXPECT_TRUE(check(c, z));
    EXPECT_TRUE(c.psd(z.Q.data(), nx));
  }
}

TEST(StageHessianCheck, RejectsIndefiniteStageHessians) {
  for (Eigen::Index nx : {2, 6, 14, 18}) {
    StageHessianCheck c(nx, 4);
    for (unsigned seed = 0; seed < 5; ++seed) {
      // Q itself PSD, but the coupling S makes [Q S'; S R] indefinite: Schur complement Q - S'R^-1 S has a
      // negative eigenvalue of -1e-3 relative to its scale.
      Stage s = stage(nx, 4, nx / 2, seed);
      std::mt19937 g(seed + 100);
      Eigen::VectorXd v = testing::random_matrix(g, nx, 1);
      v.normalize();
      s.Q -= (1e-3 * s.Q.norm() + 1e-3) * v * v.transpose();
      EXPECT_FALSE(check(c, s)) << "nx " << nx;
      // A plainly negative definite terminal Q.
      const MatrixXd q = -MatrixXd::Identity(nx, nx);
      EXPECT_FALSE(c.psd(q.data(), nx));
    }
    const MatrixXd r = -MatrixXd::Identity(4, 4);
    EXPECT_FALSE(c.input_hessian_positive_definite(r.data(), 4));
  }
}

}  // namespace
}  // namespace semiactive::solver::detail
