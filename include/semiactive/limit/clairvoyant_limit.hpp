#pragma once
/// The clairvoyant limit of one run: the damping command sequence u_0..u_{N-1} (the whole road known, the
/// true state) that minimises the objective of limit_objective.hpp on the plant of limit_plant.hpp, by
/// sequential convex programming with a trust region:
///
///   1. simulate the plant with the current sequence (the true plant: tyre contact and bump stops act as
///      they do in the simulator);
///   2. linearise each period along it (LimitPlant::period: A_k, B_k and the samples' derivatives) and solve
///      the Gauss-Newton LQ problem over all N stages with FMPC (one OcpQp of N stages, 18 states, 4 inputs,
///      Riccati: time and memory linear in N), with the command bounds and the box |du| <= radius;
///   3. accept the step when the simulated objective falls; the radius grows when the true decrease is close
///      to the predicted one (ratio > 0.75 at the region's edge), shrinks when it is far (< 0.25) or the step
///      is refused.
/// Every accepted step lowers the true objective, so the result is never worse than its start; the problem is
/// not convex, and scenario_limit.hpp starts it from passive and from the laws' own sequences.
#include <functional>
#include <string>
#include <vector>

#include "semiactive/limit/limit_objective.hpp"

namespace semiactive::limit {

struct LimitSettings {
  /// The comfort term (limit_objective.hpp): W_k, as the report's headline metric, or flat.
  ComfortWeighting comfort_weighting = ComfortWeighting::wk;
  double tyre_load_weight = 0.0;  ///< lambda [-] of the objective, >= 0
  int max_iterations = 40;        ///< LQ problems solved (SCP iterations), >= 1
  double initial_radius = 0.0;    ///< trust region on each command step [N s/m]; 0: (c_max - c_min) / 4
  double min_radius = 1.0;        ///< stop when the region is smaller [N s/m]
  /// Stop when an accepted step lowers J by less than this fraction of J, or predicts less.
  double tolerance = 1e-5;
  double qp_tolerance = 1e-4;  ///< of FMPC's accurate mode, at the start
  /// The tightest it is taken to when an LQ problem predicts no decrease (its accuracy, not the optimum, may
  /// be the cause), before the sequence is called converged.
  double min_qp_tolerance = 1e-10;
};

/// Throws std::invalid_argument naming the setting ("limit: tyre_load_weight: must be ...").
void check(const LimitSettings& settings);

struct LimitInfo {
  int iterations = 0;         ///< LQ problems solved
  int accepted = 0;           ///< steps that lowered the objective
  long qp_iterations = 0;     ///< FMPC interior-point iterations, all LQ problems
  int qp_failures = 0;        ///< LQ problems FMPC did not solve to its tolerance (its best iterate tried)
  double initial_cost = 0.0;  ///< J of the start
  double cost = 0.0;          ///< J of the result
  double radius = 0.0;        ///< trust region at the end [N s/m]
  std::string stop;           ///< "converged", "radius", "iterations" or "lq problem: <status>"
  double seconds = 0.0;       ///< wall time
  double seconds_linearise = 0.0, seconds_lq = 0.0, seconds_simulate = 0.0;  ///< its parts [s]
};

struct LimitResult {
  std::vector<model::CornerVector> commands;  ///< N, inside [c_min, c_max]
  Trajectory trajectory;                      ///< of the commands
  LimitInfo info;
};

/// Improves `start` (N >= 1 commands; clamped into the bounds) by SCP. `progress`, when set, is called after
/// every iteration.
LimitResult improve(const LimitPlant& plant, std::vector<model::CornerVector> start,
                    const LimitSettings& settings,
                    const std::function<void(const LimitInfo&)>& progress = {});

}  // namespace semiactive::limit
