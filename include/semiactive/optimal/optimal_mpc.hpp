#pragma once
/// `optimal-mpc`: the slides' "optimal solution", the yardstick of the LPV approximation.
///
/// Decision variables: the four total damper forces F_j (4, N) held over each step j = 0..N-1 of the
/// horizon. The prediction uses the undamped discrete model (ZOH of FullCarModel::undamped_A with the
/// road and the damper forces as inputs), so the deflection rate rho_j = E q_dot_j along the predicted
/// trajectory is an affine function of the decision variables, and the true, bilinear dissipativity
/// constraint holds at every step:
///
///   c_min rho_j^2 <= F_j rho_j <= c_max rho_j^2   (per corner; at j = 0 rho_0 is known: a box on F_0).
///
/// Cost: the terms of mpc_settings.hpp evaluated on the same outputs (the heave acceleration over
/// j -> j+1 uses F_j), with the input term on the force beyond nominal, u_j = F_j - c_nom rho_j,
/// weighted by Qu / rho_ref^2 (Qu of mpc_settings.hpp, rho_ref = `reference_deflection_rate`): the LPV
/// term Qu delta_c^2 = Qu u^2 / rho^2 with rho at a typical rate, since the exact one is singular at
/// rho = 0. Non-convex; solved by IPOPT (exact Hessian, MUMPS), warm started with the previous forces
/// shifted by one step.
///
/// Command: c = F_0 / rho_0 clamped to [c_min, c_max] (nominal damping when |rho_0| < 1e-4 m/s).
/// Fallback (nominal, fallback = true): NaN/Inf in the estimate, IPOPT failure or a non-finite result.
///
/// NOT a real-time law: compute() allocates (IPOPT does) and takes milliseconds. It never throws.
///
/// IPOPT is optional at configure time (SEMIACTIVE_WITH_IPOPT): without it optimal_mpc_available() is
/// false, make_optimal_mpc throws saying so, and the class OptimalMpc has no definition.
#include <memory>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/model/discretisation.hpp"

namespace semiactive::optimal {

/// The tuning optimal-mpc has by name: the slides' horizon (IPOPT is far slower per variable than the
/// real-time solvers).
inline constexpr std::string_view kOptimalMpcTuning = "slides";

/// The optimal-mpc settings: the cost of the other MPC laws (a named preset: no default) and IPOPT's.
struct OptimalMpcSettings {
  control::MpcCostSettings cost;
  int max_iterations = 200;                ///< IPOPT max_iter, key `max_iterations`
  double tolerance = 1e-7;                 ///< IPOPT tol, key `tolerance`
  double reference_deflection_rate = 0.1;  ///< rho_ref [m/s], key `reference_deflection_rate`
};

/// Reads the optimal-mpc keys (not the cost ones) into s, validating each.
void read_optimal_mpc_settings(io::TomlTable* table, OptimalMpcSettings& s);

/// True when semiactive was built with IPOPT (else optimal-mpc cannot be made).
bool optimal_mpc_available() noexcept;

/// The optimal MPC law (see the file comment); exists only when optimal_mpc_available().
class OptimalMpc final : public control::Controller {
 public:
  OptimalMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
             OptimalMpcSettings settings);
  ~OptimalMpc() override;
  OptimalMpc(const OptimalMpc&) = delete;
  OptimalMpc& operator=(const OptimalMpc&) = delete;

  std::string_view name() const override { return "optimal-mpc"; }
  void reset() override;
  /// Allocates; never throws.
  control::DampingCommand compute(const control::ControllerInput& input) noexcept override;

  /// Forces F (4N, [N]) of the last successful solve, and the deflection rates (4N, [m/s]) predicted
  /// with them (rho_0 first).
  const Eigen::VectorXd& forces() const noexcept;
  Eigen::VectorXd predicted_deflection_rates() const;
  /// max over the horizon of the violation of the bilinear constraints by forces() [N m/s] (0: satisfied).
  double max_dissipativity_violation() const;
  /// IPOPT's return status of the last solve (Ipopt::ApplicationReturnStatus as an int).
  int last_status() const noexcept;
  int last_iterations() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Throws std::invalid_argument on bad settings, std::runtime_error when IPOPT does not start or
/// semiactive was built without it (optimal_mpc_available() false).
std::unique_ptr<control::Controller> make_optimal_mpc(const model::FullCarModel& car,
                                                      const model::DiscreteModel& discrete,
                                                      OptimalMpcSettings settings);

}  // namespace semiactive::optimal
