#pragma once
/// The mean square of an output over one sampling period with held inputs (a sampled-data cost).
///
/// With x_dot = A x + B u and u held over [0, Ts], the output y = h [x; u] is a continuous signal;
/// its mean square over the period is exactly
///
///   (1/Ts) int_0^Ts y(t)^2 dt = z' M z,   z = [x(0); u],   M = (1/Ts) int_0^Ts e^{F't} h'h e^{Ft} dt,
///
/// F = [[A, B], [0, 0]] the generator of [x; u]. M follows from one matrix exponential (Van Loan 1978):
/// exp([[-F', h'h], [0, F]] Ts) = [[., Phi12], [0, Phi22]] and int = Phi22' Phi12. A controller that
/// weights y only at the sampling instants (the "sampled" cost, M = h'h) ignores what the signal does
/// between them, where a held damper force acts.
#include <Eigen/Dense>

namespace semiactive::model {

/// M (n+m x n+m, symmetric PSD) of the period mean square of y = h [x; u].
/// @param A  n x n continuous dynamics;  @param B  n x m held inputs;  @param h  1 x (n+m) output row.
/// @param ts the period [s], finite > 0.
/// @throws std::invalid_argument on bad sizes, a non-finite entry or ts <= 0.
Eigen::MatrixXd period_mean_square(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                   const Eigen::RowVectorXd& h, double ts);

/// A factor G (r x n, r = n) with G'G = M for a symmetric PSD M: rows sqrt(lambda_i) v_i' of its eigen-
/// decomposition, eigenvalues below rounding level (1e-13 of the largest) set to zero.
Eigen::MatrixXd psd_factor(const Eigen::MatrixXd& M);

}  // namespace semiactive::model
