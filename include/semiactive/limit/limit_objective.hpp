#pragma once
/// The objective of the clairvoyant limit over a whole run of N periods (n plant steps each), the quantities
/// the metrics report (metrics/closed_loop_metrics.hpp) computed from the same samples:
///
///   J(u) = comfort + lambda / (4 N n) sum_steps sum_corners (F_dyn / F_static)^2
///
///   comfort, flat: 1/(N n) sum_steps (a_start^2 + a_end^2) / 2, the square of heave_acceleration_rms (each
///                  step's square integrated by the trapezoid from its two one-sided values);
///   comfort, wk:   1/(N n) sum_i y_i^2, y the digital W_k filter (metrics::WkFilter at the plant rate) fed
///                  at each step's end the mean of the two one-sided values there (a_end of the step, a_start
///                  of the next; a_end alone at the run's end): the square of heave_acceleration_wk_rms.
///
/// Every residual is linear in the period's samples and in the objective's own state z (the W_k filter's
/// states and the last step's a_end, which the next period's first input needs; none for flat):
///
///   r_k = L_k [samples_k; z_k],   z_{k+1} = M_k [samples_k; z_k],   r_N = T z_N,   J = |r|^2,
///
/// so J is a sum of squared residuals with the Gauss-Newton model J(u + du) ~ |r + dr|^2 that the SCP's LQ
/// problems minimise, on the period state [X; z] (18 + 0 or 18 + 9 states).
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/limit/limit_plant.hpp"

namespace semiactive::limit {

/// What the comfort term weights: the heave acceleration itself, or as ISO 2631-1 W_k weights it.
enum class ComfortWeighting { flat, wk };
std::string_view to_string(ComfortWeighting weighting);
/// "flat" or "wk"; otherwise std::invalid_argument "<where>: must be \"flat\" or \"wk\", got ...".
ComfortWeighting comfort_weighting_from(std::string_view name, const std::string& where);
/// The metric (metrics::ClosedLoopMetrics JSON key) whose square the comfort term is.
std::string_view comfort_metric(ComfortWeighting weighting);

inline constexpr int kMaxObjectiveStates = 9;  ///< W_k at 1 kHz: 4 biquads (8) and the last a_end
using ObjectiveState = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxObjectiveStates, 1>;

/// The linear maps of the objective for one plant, run length and weighting.
class LimitObjective {
 public:
  /// `periods` >= 1, lambda finite and >= 0 (std::invalid_argument otherwise).
  LimitObjective(const LimitPlant& plant, long periods, ComfortWeighting weighting, double lambda);

  ComfortWeighting weighting() const { return weighting_; }
  double tyre_load_weight() const { return lambda_; }
  long periods() const { return periods_; }
  int states() const { return static_cast<int>(M_.rows()); }  ///< nz: 0 (flat) or 2 W_k sections + 1
  int comfort_rows() const { return comfort_rows_; }          ///< the first rows of r_k
  int tyre_rows() const { return tyre_rows_; }                ///< the rows after them (4 n)
  /// L_k, (comfort + tyre rows) x (6 n + nz): the tyre rows without lambda (their weight in J is lambda).
  const Eigen::MatrixXd& residual_map(long k) const { return k == 0 ? L_first_ : L_; }
  /// M_k, nz x (6 n + nz).
  const Eigen::MatrixXd& state_map(long k) const { return k == 0 ? M_first_ : M_; }
  /// T, (1 or 0) x nz: the comfort residual of the run's last instant.
  const Eigen::MatrixXd& terminal_map() const { return T_; }
  ObjectiveState initial_state() const { return ObjectiveState::Zero(states()); }

 private:
  ComfortWeighting weighting_;
  double lambda_;
  long periods_;
  int comfort_rows_ = 0, tyre_rows_ = 0;
  Eigen::MatrixXd L_first_, L_, M_first_, M_, T_;
};

/// A command sequence run through the plant: the period states and the objective's parts.
struct Trajectory {
  std::vector<PeriodState> states;               ///< N + 1 (X_0 .. X_N)
  std::vector<ObjectiveState> objective_states;  ///< N + 1 (z_0 .. z_N)
  std::vector<double> times;         ///< N + 1, the start of each period as the plant's clock reads it [s]
  double comfort_mean_square = 0.0;  ///< the comfort term [(m/s^2)^2]: the square of its metric
  double tyre_mean_square = 0.0;     ///< mean over corners and steps of (F_dyn / F_static)^2 [-]
  double cost = 0.0;                 ///< J
};

/// Runs `commands` (N = objective.periods(), inside the bounds) through the plant from X_0.
Trajectory simulate(const LimitPlant& plant, const LimitObjective& objective,
                    const std::vector<model::CornerVector>& commands);

/// dJ/du_k for every period (4 each), exact for the discrete plant: the adjoint of the periods' derivatives
/// on [X; z], p_N = dl_N/dz_N, p_k = dl_k/d[X_k; z_k] + A_k' p_{k+1}, dJ/du_k = dl_k/du_k + B_k' p_{k+1}.
/// Writes J into `cost` when set.
std::vector<model::CornerVector> objective_gradient(const LimitPlant& plant, const LimitObjective& objective,
                                                    const std::vector<model::CornerVector>& commands,
                                                    double* cost = nullptr);

}  // namespace semiactive::limit
