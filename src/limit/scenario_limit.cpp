#include "semiactive/limit/scenario_limit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "semiactive/catalogue/replay_law.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"
#include "semiactive/run/closed_loop_run.hpp"

namespace semiactive::limit {

namespace {

LimitDamperSettings damper_of(const sim::Scenario& s) {
  LimitDamperSettings d;
  d.kind = s.damper == sim::DamperKind::ideal ? LimitDamper::ideal : LimitDamper::er;
  d.bounds = model::DampingBounds::of(s.vehicle);
  d.time_constant = s.vehicle.damper.time_constant;
  d.er = s.er_damper;
  return d;
}

/// The scenario as the limit takes it, checked before anything is built.
const sim::Scenario& checked(const sim::Scenario& s, ComfortWeighting weighting) {
  const std::string file = s.file.empty() ? std::string("scenario") : s.file.string();
  if (s.steps() > kMaxLimitPeriods) {
    std::ostringstream m;
    m << file << ": scenario.duration: " << s.duration_s << " s gives " << s.steps()
      << " control periods; the limit takes at most " << kMaxLimitPeriods << " (its LQ problem holds about "
      << bytes_per_period(weighting) / 1000 << " kB a period with comfort_weighting " << to_string(weighting)
      << ": " << s.steps() * bytes_per_period(weighting) / 1'000'000 << " MB); shorten the run (--duration)";
    throw std::invalid_argument(m.str());
  }
  if (!s.faults.empty())
    throw std::invalid_argument(file + ": fault: the limit is that of the nominal car; the scenario has " +
                                std::to_string(s.faults.size()) + " [[fault]] table(s)");
  return s;
}

std::vector<model::CornerVector> commands_of(const metrics::ClosedLoopLog& log) {
  std::vector<std::vector<double>> columns;
  for (auto corner : model::kCornerNames)
    columns.push_back(log.control.column("command_" + std::string(corner)));
  std::vector<model::CornerVector> out(columns[0].size());
  for (std::size_t k = 0; k < out.size(); ++k)
    for (int c = 0; c < model::kCorners; ++c) out[k](c) = columns[static_cast<std::size_t>(c)][k];
  return out;
}

std::string fixed(double v, int digits = 4) {
  std::ostringstream out;
  out.precision(digits);
  out << v;
  return out.str();
}

}  // namespace

ScenarioLimitProblem::ScenarioLimitProblem(const sim::Scenario& scenario, ScenarioLimitSettings settings,
                                           std::function<void(const std::string&)> progress)
    : scenario_(checked(scenario, settings.scp.comfort_weighting)),
      settings_(std::move(settings)),
      progress_(std::move(progress)),
      car_(scenario.vehicle),
      road_(road::make_road_profile(scenario.road), scenario.speed_mps, scenario.vehicle.wheelbase(),
            scenario.start_distance_m, road::HalfTracks{scenario.vehicle.tf, scenario.vehicle.tr}),
      plant_(car_, road_, scenario.plant, damper_of(scenario), scenario.ts) {
  check(settings_.scp);
  if (settings_.refined_starts < 0) throw std::invalid_argument("limit: refined_starts: must be >= 0");
  std::vector<std::string> laws = settings_.start_laws;
  if (laws.empty())
    for (const realtime_catalogue::ControllerInfo& law : realtime_catalogue::realtime_controller_catalogue())
      laws.push_back(law.name);
  laws.erase(std::remove(laws.begin(), laws.end(), "passive"), laws.end());
  laws.insert(laws.begin(), "passive");
  for (const std::string& law : laws) {
    if (progress_) progress_("run " + law + " (a start)");
    const run::RunRecord record = run::run_scenario(scenario_, law);
    names_.push_back(law);
    sequences_.push_back(commands_of(record.log));
    metrics_.push_back(record.metrics);
  }
}

metrics::ClosedLoopMetrics ScenarioLimitProblem::replay(
    const std::vector<model::CornerVector>& commands) const {
  catalogue::CommandSequence sequence;
  sequence.last_hold_s = scenario_.ts;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    sequence.start_times.push_back(static_cast<double>(k) * scenario_.ts);
    sequence.commands.push_back(commands[k]);
  }
  sim::RunOptions options;
  const model::DampingBounds bounds = plant_.bounds();
  options.controller = [&](const sim::Scenario&, const model::FullCarModel&, const model::DiscreteModel&) {
    return std::make_unique<catalogue::ReplayLaw>(sequence, bounds);
  };
  return run::run_scenario(scenario_, "replay", options).metrics;
}

ScenarioLimit ScenarioLimitProblem::solve(double lambda, const std::vector<model::CornerVector>* previous,
                                          bool all_starts) const {
  const auto clock_start = std::chrono::steady_clock::now();
  LimitSettings scp = settings_.scp;
  scp.tyre_load_weight = lambda;
  check(scp);
  const LimitObjective objective(plant_, scenario_.steps(), scp.comfort_weighting, lambda);
  std::vector<const std::vector<model::CornerVector>*> sequences;
  ScenarioLimit out;
  out.tyre_load_weight = lambda;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    sequences.push_back(&sequences_[i]);
    LimitStart start;
    start.name = names_[i];
    start.cost = simulate(plant_, objective, sequences_[i]).cost;
    out.starts.push_back(start);
  }
  if (previous != nullptr) {
    sequences.push_back(previous);
    LimitStart start;
    start.name = "previous point";
    start.cost = simulate(plant_, objective, *previous).cost;
    out.starts.push_back(start);
  }
  // Passive (index 0) and the best `refined_starts` others.
  std::vector<std::size_t> order(out.starts.size() - 1);
  std::iota(order.begin(), order.end(), 1);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return out.starts[a].cost < out.starts[b].cost; });
  order.resize(std::min<std::size_t>(order.size(), static_cast<std::size_t>(settings_.refined_starts)));
  order.insert(order.begin(), 0);
  if (!all_starts) {
    order.assign(1, 0);
    for (std::size_t i = 1; i < out.starts.size(); ++i)
      if (out.starts[i].cost < out.starts[order[0]].cost) order[0] = i;
  }
  for (LimitStart& s : out.starts) s.refined_cost = s.cost;
  std::size_t best = 0;
  for (std::size_t i = 1; i < out.starts.size(); ++i)
    if (out.starts[i].cost < out.starts[best].cost) best = i;
  std::vector<model::CornerVector> best_commands = *sequences[best];
  double best_cost = out.starts[best].cost;
  for (std::size_t i : order) {
    LimitStart& start = out.starts[i];
    if (progress_)
      progress_("lambda " + fixed(lambda) + ": SCP from " + start.name + " (J = " + fixed(start.cost, 6) +
                ")");
    LimitResult r = improve(plant_, *sequences[i], scp, [&](const LimitInfo& info) {
      if (progress_)
        progress_("  iteration " + std::to_string(info.iterations) + ": J = " + fixed(info.cost, 8) +
                  ", radius " + fixed(info.radius, 3) + " N s/m");
    });
    start.refined = true;
    start.refined_cost = r.info.cost;
    start.info = r.info;
    if (r.info.cost < best_cost) {
      best_cost = r.info.cost;
      best = i;
      best_commands = std::move(r.commands);
    }
  }
  const Trajectory t = simulate(plant_, objective, best_commands);
  out.commands = std::move(best_commands);
  out.cost = t.cost;
  out.comfort_mean_square = t.comfort_mean_square;
  out.tyre_mean_square = t.tyre_mean_square;
  out.best_start = out.starts[best].name;
  out.metrics = replay(out.commands);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  if (progress_)
    progress_("lambda " + fixed(lambda) + ": J = " + fixed(out.cost, 8) + " (from " + out.best_start + "), " +
              std::string(comfort_metric(scp.comfort_weighting)) + " " +
              fixed(comfort_of(out.metrics, scp.comfort_weighting)) + " m/s^2, tyre load " +
              fixed(out.metrics.tyre_load_rms_ratio) + ", " + fixed(out.seconds, 3) + " s");
  return out;
}

ScenarioLimit ScenarioLimitProblem::at_road_holding(double target, std::vector<ScenarioLimit>& points,
                                                    double tolerance, int max_points) const {
  if (!(std::isfinite(target) && target > 0.0))
    throw std::invalid_argument("limit: the road holding to match must be a tyre-load ratio > 0");
  const auto ratio = [](const ScenarioLimit& l) { return l.metrics.tyre_load_rms_ratio; };
  const auto close = [&](const ScenarioLimit& l) { return std::fabs(ratio(l) / target - 1.0) <= tolerance; };
  // Comfort alone first: when it holds the road as well as asked, it is the answer.
  points.push_back(solve(0.0));
  if (ratio(points.back()) <= target * (1.0 + tolerance)) return points.back();
  // The bracket (lambdas > 0): lo holds the road worse than the target, hi better.
  bool have_lo = false, have_hi = false;
  double lo = 0.0, hi = 0.0, r_lo = 0.0, r_hi = 0.0;
  double lambda = 1.0;
  std::size_t best = 0;
  while (static_cast<int>(points.size()) < max_points) {
    points.push_back(solve(lambda, &points.back().commands, false));
    const ScenarioLimit& p = points.back();
    if (std::fabs(ratio(p) - target) < std::fabs(ratio(points[best]) - target)) best = points.size() - 1;
    if (close(p)) return p;
    if (ratio(p) > target) {
      have_lo = true;
      lo = lambda;
      r_lo = ratio(p);
    } else {
      have_hi = true;
      hi = lambda;
      r_hi = ratio(p);
    }
    if (!have_hi) {
      lambda *= 4.0;
    } else if (!have_lo) {
      lambda /= 4.0;
    } else {
      // Secant on log lambda between the bracket's ends, kept inside it.
      const double x0 = std::log(lo), x1 = std::log(hi);
      const double x = x0 + (target - r_lo) * (x1 - x0) / (r_hi - r_lo);
      lambda = std::exp(std::clamp(x, std::min(x0, x1) + 0.1 * std::fabs(x1 - x0),
                                   std::max(x0, x1) - 0.1 * std::fabs(x1 - x0)));
    }
  }
  return points[best];
}

const ScenarioLimit& best_comfort_at_passive_road_holding(const ScenarioLimitProblem& problem,
                                                          const std::vector<ScenarioLimit>& front) {
  const double passive = problem.law_metrics().front().tyre_load_rms_ratio;
  const ComfortWeighting w = problem.comfort_weighting();
  const ScenarioLimit* best = nullptr;
  for (const ScenarioLimit& p : front)
    if (p.metrics.tyre_load_rms_ratio <= passive &&
        (best == nullptr || comfort_of(p.metrics, w) < comfort_of(best->metrics, w)))
      best = &p;
  return best != nullptr ? *best : front.back();
}

std::vector<ScenarioLimit> limit_front(const ScenarioLimitProblem& problem,
                                       const std::vector<double>& lambdas) {
  std::vector<ScenarioLimit> front;
  // The first point refines passive and the best laws; each later one only its best start (every start's
  // cost is still evaluated): the previous point, of a lambda close to its own, is almost always that start
  // and is near its optimum already.
  for (double lambda : lambdas)
    front.push_back(front.empty() ? problem.solve(lambda)
                                  : problem.solve(lambda, &front.back().commands, false));
  return front;
}

std::vector<double> front_weights(int points) {
  if (points < 2) throw std::invalid_argument("limit: --front: needs at least 2 points");
  std::vector<double> w{0.0};
  for (int i = 0; i < points - 1; ++i)
    w.push_back(points == 2 ? 1.0 : std::pow(10.0, -1.0 + 4.0 * i / static_cast<double>(points - 2)));
  return w;
}

double comfort_of(const metrics::ClosedLoopMetrics& m, ComfortWeighting weighting) {
  return weighting == ComfortWeighting::flat ? m.heave_acceleration_rms : m.heave_acceleration_wk_rms;
}

double comfort_at_road_holding(const std::vector<ScenarioLimit>& front, ComfortWeighting weighting,
                               double ratio) {
  std::vector<std::pair<double, double>> p;
  for (const ScenarioLimit& l : front)
    p.emplace_back(l.metrics.tyre_load_rms_ratio, comfort_of(l.metrics, weighting));
  std::sort(p.begin(), p.end());
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    if (p[i].first <= ratio && ratio <= p[i + 1].first) {
      const double span = p[i + 1].first - p[i].first;
      if (span <= 0.0) return std::min(p[i].second, p[i + 1].second);
      const double s = (ratio - p[i].first) / span;
      return p[i].second + s * (p[i + 1].second - p[i].second);
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace semiactive::limit
