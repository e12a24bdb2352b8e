#pragma once
/// The clairvoyant limit of a scenario (`semiactive limit`, `semiactive.limit`): the plant of the scenario's
/// car and damper (limit_plant.hpp), started from passive and from the command sequences of the laws run on
/// the same scenario (each law's closed-loop run, its estimator included: the plant is deterministic, so its
/// sequence played open loop gives the same run), the best starts refined by SCP (clairvoyant_limit.hpp),
/// the best result kept: the limit is never worse (in its objective) than passive or any law started from.
/// Its metrics are those of its sequence replayed in the closed loop by the `replay` law, read as every
/// law's.
///
/// Tyre lift-off and bump stops: the simulation is the true plant (the wheel leaves the road, the stop
/// pushes), and the linearisation is that of the plant along the trajectory, on the branch it is on; a
/// step that crosses a branch is judged by the true simulation like any other (accepted only if the
/// objective falls).
#include <functional>
#include <string>
#include <vector>

#include "semiactive/limit/clairvoyant_limit.hpp"
#include "semiactive/metrics/closed_loop_metrics.hpp"
#include "semiactive/road/wheel_road.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::limit {

/// The longest run the limit takes (2 min at Ts = 5 ms): the LQ problem, the solver and the runs hold about
/// bytes_per_period per control period (docs/limit.md: measured peaks), linear in the run's length.
inline constexpr long kMaxLimitPeriods = 24'000;
/// 18 OCP states a stage (flat), 27 (W_k: the filter's states).
inline constexpr long bytes_per_period(ComfortWeighting weighting) {
  return weighting == ComfortWeighting::flat ? 55'000 : 90'000;
}

struct ScenarioLimitSettings {
  LimitSettings scp;
  /// The laws whose sequences are starts (run on the scenario); empty: every real-time law of the catalogue.
  std::vector<std::string> start_laws;
  int refined_starts = 1;  ///< besides passive, how many of the best other starts SCP refines (>= 0)
};

/// One start: a law's sequence (or passive, or the previous point of a front) and what SCP made of it.
struct LimitStart {
  std::string name;
  double cost = 0.0;          ///< J of the sequence as it is
  bool refined = false;       ///< SCP was run from it
  double refined_cost = 0.0;  ///< J after SCP (the cost when not refined)
  LimitInfo info;             ///< of its SCP, when refined
};

struct ScenarioLimit {
  double tyre_load_weight = 0.0;              ///< lambda
  std::vector<model::CornerVector> commands;  ///< N, the limit's sequence [N s/m]
  double cost = 0.0;                          ///< J
  double comfort_mean_square = 0.0;           ///< the objective's comfort term [(m/s^2)^2]
  double tyre_mean_square = 0.0;              ///< [-]
  std::string best_start;                     ///< the start it came from
  std::vector<LimitStart> starts;
  metrics::ClosedLoopMetrics metrics;  ///< of the sequence replayed in the closed loop
  double seconds = 0.0;                ///< wall time of this solve (the starts' runs not included)
};

/// A scenario read for the limit: its plant, passive's and the laws' runs (made once, for every lambda).
class ScenarioLimitProblem {
 public:
  /// Runs the start laws. Throws std::invalid_argument "file: key: reason" for a run too long for the limit
  /// (more than kMaxLimitPeriods), a scenario with faults, or an unknown law. `progress` gets one line per
  /// stage (may be empty).
  ScenarioLimitProblem(const sim::Scenario& scenario, ScenarioLimitSettings settings,
                       std::function<void(const std::string&)> progress = {});

  /// The limit for the tyre-load weight lambda; `previous` (may be null) is one more start. `all_starts`:
  /// SCP refines passive and the best `refined_starts` others; otherwise only the best start (every start's
  /// cost is still evaluated and the best kept).
  ScenarioLimit solve(double lambda, const std::vector<model::CornerVector>* previous = nullptr,
                      bool all_starts = true) const;
  /// The limit at a road holding: the lambda whose limit has `tyre_load_rms_ratio` within `tolerance`
  /// (relative) of the target, searched by bracketing and secant steps on log lambda, each point started from
  /// the one before (at most `max_points` solves). Every point solved is appended to `points`.
  ScenarioLimit at_road_holding(double tyre_load_rms_ratio, std::vector<ScenarioLimit>& points,
                                double tolerance = 0.005, int max_points = 8) const;
  /// The metrics of a sequence replayed in the closed loop (the `replay` law in run::run_scenario).
  metrics::ClosedLoopMetrics replay(const std::vector<model::CornerVector>& commands) const;

  const LimitPlant& plant() const { return plant_; }
  ComfortWeighting comfort_weighting() const { return settings_.scp.comfort_weighting; }
  const sim::Scenario& scenario() const { return scenario_; }
  /// Passive first, then the start laws: their names, sequences and closed-loop metrics.
  const std::vector<std::string>& law_names() const { return names_; }
  const std::vector<std::vector<model::CornerVector>>& law_sequences() const { return sequences_; }
  const std::vector<metrics::ClosedLoopMetrics>& law_metrics() const { return metrics_; }

 private:
  sim::Scenario scenario_;
  ScenarioLimitSettings settings_;
  std::function<void(const std::string&)> progress_;
  model::FullCarModel car_;
  road::WheelRoad road_;
  LimitPlant plant_;
  std::vector<std::string> names_;
  std::vector<std::vector<model::CornerVector>> sequences_;
  std::vector<metrics::ClosedLoopMetrics> metrics_;
};

/// The limit front: the limit for each lambda (in the given order): the first from every start (solve), each
/// later one also started from the one before, SCP refining only the best start.
std::vector<ScenarioLimit> limit_front(const ScenarioLimitProblem& problem,
                                       const std::vector<double>& lambdas);

/// `points` lambdas log-spaced over [0.1, 1000] after lambda = 0 (points >= 2).
std::vector<double> front_weights(int points);

/// The comfort metric the objective weights (heave_acceleration_rms or heave_acceleration_wk_rms) [m/s^2].
double comfort_of(const metrics::ClosedLoopMetrics& metrics, ComfortWeighting weighting);

/// The point of a front that stands for the limit beside it: the best comfort (comfort_of, the problem's
/// weighting) at a road holding no worse than passive's (the problem's first law), else the front's last
/// point. `front` must not be empty.
const ScenarioLimit& best_comfort_at_passive_road_holding(const ScenarioLimitProblem& problem,
                                                          const std::vector<ScenarioLimit>& front);

/// The comfort (comfort_of) of the front at a road holding (tyre_load_rms_ratio), interpolated linearly
/// between the two points that bracket it; NaN when the front does not reach it.
double comfort_at_road_holding(const std::vector<ScenarioLimit>& front, ComfortWeighting weighting,
                               double tyre_load_rms_ratio);

}  // namespace semiactive::limit
