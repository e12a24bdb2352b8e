#pragma once
/// Internal: convexity of the stage Hessians [Q S'; S R] (scaled data), without allocating.
///
/// R > 0 is checked by a Cholesky factorisation R = L L'. Given that, [Q S'; S R] is positive semidefinite
/// if and only if the Schur complement Q - S'R^{-1}S = Q - Z'Z (Z = L^{-1} S) is, which is checked by its
/// smallest eigenvalue against a relative tolerance. Unlike an LDLT of the whole matrix, this accepts
/// rank-deficient PSD stage Hessians (output weights C'C, zero rows in Q): a zero pivot in an LDLT divides
/// by rounding noise.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace semiactive::solver::detail {

class StageHessianCheck {
 public:
  StageHessianCheck(Eigen::Index nx, Eigen::Index nu);

  /// Relative tolerance: the smallest eigenvalue may be down to -tolerance * max(1, largest |eigenvalue|,
  /// largest |Q_ii|).
  static constexpr double kTolerance = 1e-9;

  /// R (nu x nu, column-major, leading dimension ldr) positive definite. Keeps the factor for psd().
  bool input_hessian_positive_definite(const double* R, Eigen::Index ldr);
  /// [Q S'; S R] positive semidefinite, R the matrix of the last successful input_hessian_positive_definite.
  /// Q is nx x nx (leading dimension ldq), S nu x nx (lds).
  bool stage_hessian_psd(const double* Q, Eigen::Index ldq, const double* S, Eigen::Index lds);
  /// Q (nx x nx) positive semidefinite (the terminal Hessian).
  bool psd(const double* Q, Eigen::Index ldq);

 private:
  bool schur_psd();
  Eigen::Index nx_, nu_;
  Eigen::MatrixXd L_, Z_, schur_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig_;
};

}  // namespace semiactive::solver::detail
