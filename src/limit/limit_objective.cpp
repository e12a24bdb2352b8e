#include "semiactive/limit/limit_objective.hpp"

#include <cmath>
#include <stdexcept>

#include "semiactive/metrics/iso2631_weighting.hpp"

namespace semiactive::limit {

std::string_view to_string(ComfortWeighting weighting) {
  return weighting == ComfortWeighting::flat ? "flat" : "wk";
}

ComfortWeighting comfort_weighting_from(std::string_view name, const std::string& where) {
  if (name == "flat") return ComfortWeighting::flat;
  if (name == "wk") return ComfortWeighting::wk;
  throw std::invalid_argument(where + ": must be \"flat\" or \"wk\", got \"" + std::string(name) + "\"");
}

std::string_view comfort_metric(ComfortWeighting weighting) {
  return weighting == ComfortWeighting::flat ? "heave_acceleration_rms" : "heave_acceleration_wk_rms";
}

LimitObjective::LimitObjective(const LimitPlant& plant, long periods, ComfortWeighting weighting,
                               double lambda)
    : weighting_(weighting), lambda_(lambda), periods_(periods) {
  if (periods < 1) throw std::invalid_argument("limit: the run has no control period");
  if (!(std::isfinite(lambda) && lambda >= 0.0))
    throw std::invalid_argument("limit: tyre_load_weight: must be finite and >= 0");
  const int n = plant.steps_per_period();
  const Eigen::Index values = static_cast<Eigen::Index>(kSampleValues) * n;
  const double samples = static_cast<double>(periods) * n;
  const double comfort_weight = 1.0 / std::sqrt(samples);
  tyre_rows_ = model::kCorners * n;
  const auto tyre_rows = [&](Eigen::MatrixXd& L) {
    for (int j = 0; j < n; ++j)
      for (int c = 0; c < model::kCorners; ++c)
        L(comfort_rows_ + model::kCorners * j + c, kSampleValues * j + 2 + c) =
            1.0 / (std::sqrt(4.0 * samples) * plant.static_load()(c));
  };
  if (weighting == ComfortWeighting::flat) {
    comfort_rows_ = 2 * n;
    L_ = Eigen::MatrixXd::Zero(comfort_rows_ + tyre_rows_, values);
    for (int j = 0; j < n; ++j) {
      L_(2 * j, kSampleValues * j) = comfort_weight / std::sqrt(2.0);
      L_(2 * j + 1, kSampleValues * j + 1) = comfort_weight / std::sqrt(2.0);
    }
    tyre_rows(L_);
    L_first_ = L_;
    M_ = M_first_ = Eigen::MatrixXd::Zero(0, values);
    T_ = Eigen::MatrixXd::Zero(0, 0);
    return;
  }
  // W_k: the filter's inputs as rows of coefficients over [samples; f; e], run through the filter in turn.
  const metrics::WkFilterStateSpace wk = metrics::WkFilter(1.0 / plant.step()).state_space();
  const Eigen::Index nf = wk.A.rows(), nz = nf + 1, cols = values + nz;
  comfort_rows_ = n;
  const auto build = [&](bool first, Eigen::MatrixXd& L, Eigen::MatrixXd& M) {
    L = Eigen::MatrixXd::Zero(comfort_rows_ + tyre_rows_, cols);
    Eigen::MatrixXd f = Eigen::MatrixXd::Zero(nf, cols);
    f.middleCols(values, nf).setIdentity();
    const auto input = [&](int row, const Eigen::RowVectorXd& x) {
      L.row(row) = comfort_weight * (wk.c * f + wk.d * x);
      f = wk.A * f + wk.b * x;
    };
    // The instant that ends the previous period (its last a_end, this period's first a_start): no sample
    // in the first period (the metrics' first is at the end of the first step), its row stays zero.
    if (!first) {
      Eigen::RowVectorXd x = Eigen::RowVectorXd::Zero(cols);
      x(values + nf) = 0.5;
      x(0) = 0.5;
      input(0, x);
    }
    for (int j = 0; j + 1 < n; ++j) {
      Eigen::RowVectorXd x = Eigen::RowVectorXd::Zero(cols);
      x(kSampleValues * j + 1) = 0.5;
      x(kSampleValues * (j + 1)) = 0.5;
      input(j + 1, x);
    }
    Eigen::MatrixXd tyre = Eigen::MatrixXd::Zero(comfort_rows_ + tyre_rows_, values);
    tyre_rows(tyre);
    L.leftCols(values) += tyre;
    M = Eigen::MatrixXd::Zero(nz, cols);
    M.topRows(nf) = f;
    M(nf, kSampleValues * (n - 1) + 1) = 1.0;  // e: this period's last a_end
  };
  build(true, L_first_, M_first_);
  build(false, L_, M_);
  // The run's last instant: a_end of its last step alone.
  T_ = Eigen::MatrixXd::Zero(1, nz);
  T_.leftCols(nf) = comfort_weight * wk.c;
  T_(0, nf) = comfort_weight * wk.d;
}

Trajectory simulate(const LimitPlant& plant, const LimitObjective& objective,
                    const std::vector<model::CornerVector>& commands) {
  const long N = objective.periods();
  if (static_cast<long>(commands.size()) != N)
    throw std::invalid_argument("limit: the objective is for " + std::to_string(N) +
                                " periods, the sequence has " + std::to_string(commands.size()));
  const int nz = objective.states(), rc = objective.comfort_rows(), rt = objective.tyre_rows();
  const Eigen::Index values = static_cast<Eigen::Index>(kSampleValues) * plant.steps_per_period();
  Trajectory out;
  out.states.resize(commands.size() + 1);
  out.objective_states.resize(commands.size() + 1);
  out.times.resize(commands.size() + 1);
  out.states[0] = plant.initial_state();
  out.objective_states[0] = objective.initial_state();
  double t = 0.0;
  PeriodSamples samples;
  Eigen::VectorXd v(values + nz), r(rc + rt);
  double comfort = 0.0, tyre = 0.0;
  for (long k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out.times[i] = t;
    plant.period(t, out.states[i], commands[i], out.states[i + 1], samples);
    v.head(values) = Eigen::Map<const Eigen::VectorXd>(samples.data(), values);
    v.tail(nz) = out.objective_states[i];
    r.noalias() = objective.residual_map(k) * v;
    comfort += r.head(rc).squaredNorm();
    tyre += r.tail(rt).squaredNorm();
    out.objective_states[i + 1] = objective.state_map(k) * v;
  }
  out.times[commands.size()] = t;
  comfort += (objective.terminal_map() * out.objective_states.back()).squaredNorm();
  out.comfort_mean_square = comfort;
  out.tyre_mean_square = tyre;
  out.cost = comfort + objective.tyre_load_weight() * tyre;
  return out;
}

std::vector<model::CornerVector> objective_gradient(const LimitPlant& plant, const LimitObjective& objective,
                                                    const std::vector<model::CornerVector>& commands,
                                                    double* cost) {
  const Trajectory run = simulate(plant, objective, commands);
  const long N = objective.periods();
  const int nz = objective.states(), rc = objective.comfort_rows(), rt = objective.tyre_rows();
  const Eigen::Index values = static_cast<Eigen::Index>(kSampleValues) * plant.steps_per_period();
  const Eigen::Index nx = kPeriodStates + nz;
  Eigen::VectorXd weight = Eigen::VectorXd::Ones(rc + rt);
  weight.tail(rt).setConstant(std::sqrt(objective.tyre_load_weight()));
  // d[samples; z] / d[X; z; u] of a period, and its residuals and next z through the objective's maps.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(values + nz, nx + kCommands);
  D.block(values, kPeriodStates, nz, nz).setIdentity();
  std::vector<Eigen::MatrixXd> A(commands.size()), B(commands.size());
  std::vector<Eigen::VectorXd> g(commands.size());
  PeriodSamples samples;
  PeriodJacobian jac;
  PeriodState next;
  Eigen::VectorXd v(values + nz);
  for (long k = 0; k < N; ++k) {
    const auto i = static_cast<std::size_t>(k);
    double t = run.times[i];
    plant.period(t, run.states[i], commands[i], next, samples, &jac);
    D.topLeftCorner(values, kPeriodStates) = jac.samples.leftCols<kPeriodStates>();
    D.topRightCorner(values, kCommands) = jac.samples.rightCols<kCommands>();
    v.head(values) = Eigen::Map<const Eigen::VectorXd>(samples.data(), values);
    v.tail(nz) = run.objective_states[i];
    const Eigen::VectorXd r = weight.cwiseProduct(objective.residual_map(k) * v);
    const Eigen::MatrixXd Jr = weight.asDiagonal() * (objective.residual_map(k) * D);
    g[i] = 2.0 * Jr.transpose() * r;
    const Eigen::MatrixXd Jz = objective.state_map(k) * D;
    A[i] = Eigen::MatrixXd::Zero(nx, nx);
    A[i].topLeftCorner<kPeriodStates, kPeriodStates>() = jac.A;
    A[i].bottomRows(nz) = Jz.leftCols(nx);
    B[i] = Eigen::MatrixXd(nx, kCommands);
    B[i].topRows<kPeriodStates>() = jac.B;
    B[i].bottomRows(nz) = Jz.rightCols<kCommands>();
  }
  Eigen::VectorXd p = Eigen::VectorXd::Zero(nx);
  const Eigen::MatrixXd& T = objective.terminal_map();
  p.tail(nz) = 2.0 * T.transpose() * (T * run.objective_states.back());
  std::vector<model::CornerVector> out(commands.size());
  for (long k = N - 1; k >= 0; --k) {
    const auto i = static_cast<std::size_t>(k);
    out[i] = g[i].tail<kCommands>() + B[i].transpose() * p;
    p = g[i].head(nx) + A[i].transpose() * p;
  }
  if (cost != nullptr) *cost = run.cost;
  return out;
}

}  // namespace semiactive::limit
