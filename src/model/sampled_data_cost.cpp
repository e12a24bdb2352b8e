#include "semiactive/model/sampled_data_cost.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace semiactive::model {

Eigen::MatrixXd period_mean_square(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::RowVectorXd& h, double ts) {
  const Eigen::Index n = A.rows(), m = B.cols(), nz = n + m;
  if (A.cols() != n || B.rows() != n || h.cols() != nz)
    throw std::invalid_argument("period_mean_square: sizes of A, B and h do not agree");
  if (!A.allFinite() || !B.allFinite() || !h.allFinite())
    throw std::invalid_argument("period_mean_square: A, B and h must be finite");
  if (!(std::isfinite(ts) && ts > 0.0))
    throw std::invalid_argument("period_mean_square: the period must be finite and > 0 s, got " +
                                std::to_string(ts));
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(nz, nz);
  F.topLeftCorner(n, n) = A;
  F.topRightCorner(n, m) = B;
  Eigen::MatrixXd vl = Eigen::MatrixXd::Zero(2 * nz, 2 * nz);
  vl.topLeftCorner(nz, nz) = -F.transpose() * ts;
  vl.topRightCorner(nz, nz) = h.transpose() * h * ts;
  vl.bottomRightCorner(nz, nz) = F * ts;
  const Eigen::MatrixXd phi = vl.exp();
  // int_0^Ts e^{F't} h'h e^{Ft} dt; the mean over the period is that over Ts.
  const Eigen::MatrixXd integral = phi.bottomRightCorner(nz, nz).transpose() * phi.topRightCorner(nz, nz);
  const Eigen::MatrixXd M = integral / ts;
  return 0.5 * (M + M.transpose());
}

Eigen::MatrixXd psd_factor(const Eigen::MatrixXd& M) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (M + M.transpose()));
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double floor = 1e-13 * std::fmax(lambda.cwiseAbs().maxCoeff(), 0.0);
  Eigen::VectorXd root(lambda.size());
  for (Eigen::Index i = 0; i < lambda.size(); ++i) root(i) = lambda(i) > floor ? std::sqrt(lambda(i)) : 0.0;
  return root.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace semiactive::model
