#include "semiactive/control/mpc_prediction_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/sampled_data_cost.hpp"
#include "semiactive/model/wk_weighting.hpp"

namespace semiactive::control {

namespace {
constexpr int kPositionRows = 7;
/// The largest prediction state: the car's, the valve's four and the W_k filter's four.
constexpr int kMaxPredictionStates = model::kStates + 8;
}  // namespace

std::vector<int> input_block_lengths(int horizon, int blocks) {
  if (horizon < 1 || blocks < 1) throw std::invalid_argument("input blocks: horizon and blocks must be >= 1");
  if (blocks >= horizon) return std::vector<int>(static_cast<std::size_t>(horizon), 1);
  if (blocks == 1) return {horizon};
  // Real lengths g^i, i = 0..B-1, summing to N: (g^B - 1) / (g - 1) = N, g in (1, N] by bisection.
  auto total = [&](double g) { return (std::pow(g, blocks) - 1.0) / (g - 1.0); };
  double lo = 1.0 + 1e-12, hi = static_cast<double>(horizon);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < horizon ? lo : hi) = mid;
  }
  const double g = 0.5 * (lo + hi);
  // Whole periods: the floors (g^i >= 1, so each at least one and their sum at most N), the periods left
  // to the largest remainders, then ascending.
  std::vector<int> lengths(static_cast<std::size_t>(blocks));
  std::vector<std::pair<double, std::size_t>> remainders;
  int used = 0;
  for (int i = 0; i < blocks; ++i) {
    const double r = std::pow(g, i);
    lengths[static_cast<std::size_t>(i)] = static_cast<int>(std::floor(r));
    used += lengths[static_cast<std::size_t>(i)];
    remainders.emplace_back(r - std::floor(r), static_cast<std::size_t>(i));
  }
  std::sort(remainders.begin(), remainders.end(),
            [](const auto& x, const auto& y) { return x.first > y.first; });
  for (std::size_t k = 0; used < horizon; k = (k + 1) % remainders.size(), ++used)
    ++lengths[remainders[k].second];
  std::sort(lengths.begin(), lengths.end());
  return lengths;
}

namespace {

/// The car whose A holds the linear part of the predicted damper force: damping c_lin (the ER damper's c0
/// on every corner), its spring in parallel with each suspension spring.
model::FullCarModel linear_part_car(const model::FullCarModel& car, const DamperPrediction& damper) {
  if (damper.law == DamperForceLaw::linear) return car;
  model::VehicleParameters p = car.parameters();
  for (model::AxleParameters* axle : {&p.front, &p.rear}) {
    axle->nominal_damping = damper.er.c0;
    axle->spring_stiffness += damper.added_stiffness();
  }
  return model::FullCarModel(p);
}

}  // namespace

MpcPredictionModel::MpcPredictionModel(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                       const MpcCostSettings& settings, const DamperPrediction& damper)
    : car_(&car),
      discrete_(discrete),
      settings_(settings),
      damper_(damper),
      bounds_(model::DampingBounds::of(car.parameters())) {
  validate(settings_);
  if (!(std::isfinite(damper.time_constant) && damper.time_constant >= 0.0))
    throw std::invalid_argument("MPC damper model: time_constant must be finite and >= 0 s");
  const MpcCostSettings& s = settings_;
  // The car's own damping is the linear part the model's A holds (the ER damper's c0), whatever the
  // reference: the rest of the force, from the reference on, is the input's.
  linear_damping_ = damper.linear_damping(bounds_);
  if (s.reference_damping >= 0.0)
    bounds_.nominal.setConstant(bounds_.c_min + s.reference_damping * (bounds_.c_max - bounds_.c_min));
  const int n = s.horizon;
  block_lengths_ = input_block_lengths(n, s.input_blocks == 0 ? n : s.input_blocks);
  lower_ = model::CornerVector::Constant(bounds_.c_min) - bounds_.nominal;
  upper_ = model::CornerVector::Constant(bounds_.c_max) - bounds_.nominal;
  const double range = bounds_.c_max - bounds_.c_min;
  qu_ = model::CornerVector::Constant(s.input_weight / (range * range));
  nominal_offset_ = bounds_.nominal - linear_damping_;
  has_nominal_force_ = !nominal_offset_.isZero(0.0);
  valve_decay_ = damper.valve_decay(discrete.ts);
  // Under a moving schedule the valve's lag acts on the damping, not on the force (f = phi c changes sign
  // with the rate at once): the state holds the lagged damping, the car the period's mean of it.
  moving_valve_ = s.scheduling == MpcScheduling::predicted && damper.time_constant > 0.0;
  if (moving_valve_) valve_mean_ = damper.time_constant / discrete.ts * (1.0 - valve_decay_);
  if (damper.law == DamperForceLaw::er) er_gain_ = damper.er.gain_at_reference();
  build_prediction(linear_part_car(car, damper), discrete);
  build_condensed();
}

void MpcPredictionModel::build_prediction(const model::FullCarModel& car,
                                          const model::DiscreteModel& discrete) {
  const MpcCostSettings& s = settings_;
  const bool lag = damper_.time_constant > 0.0, wk = s.comfort_weighting == ComfortWeighting::wk;
  force_state_ = model::kStates;
  filter_state_ = force_state_ + (lag ? 4 : 0);
  states_ = filter_state_ + (wk ? 4 : 0);
  const int ns = states_;
  period_model(car, discrete, lag, ad_, bv_, bw_, m_);
  mxx_ = m_.topLeftCorner(ns, ns);
  mvx_ = m_.block(ns, 0, 4, ns);
  mxw_ = m_.block(0, ns + 4, ns, 4);
  mvv_ = m_.block<4, 4>(ns, ns);
  mvw_ = m_.block<4, 4>(ns, ns + 4);
  if (moving_valve_) {
    // The car without the valve's states, in the same layout (zero rows and columns at the valve's slot):
    // the car's response to the held force of each period, v = phi (lag mean of the damping).
    Eigen::MatrixXd a, bv, bw, m;
    period_model(car, discrete, false, a, bv, bw, m);
    const int nc = static_cast<int>(a.rows());
    std::vector<int> index(static_cast<std::size_t>(nc + 8));
    for (int i = 0; i < nc + 8; ++i)
      index[static_cast<std::size_t>(i)] = i < model::kStates ? i
                                           : i < nc           ? filter_state_ + (i - model::kStates)
                                                              : ns + (i - nc);
    ad_m_ = Eigen::MatrixXd::Zero(ns, ns);
    bv_m_ = Eigen::MatrixXd::Zero(ns, 4);
    bw_m_ = Eigen::MatrixXd::Zero(ns, 4);
    m_m_ = Eigen::MatrixXd::Zero(ns + 8, ns + 8);
    for (int i = 0; i < nc; ++i) {
      const int r = index[static_cast<std::size_t>(i)];
      for (int j = 0; j < nc; ++j) ad_m_(r, index[static_cast<std::size_t>(j)]) = a(i, j);
      bv_m_.row(r) = bv.row(i);
      bw_m_.row(r) = bw.row(i);
    }
    for (int i = 0; i < nc + 8; ++i)
      for (int j = 0; j < nc + 8; ++j)
        m_m_(index[static_cast<std::size_t>(i)], index[static_cast<std::size_t>(j)]) = m(i, j);
    mxx_m_ = m_m_.topLeftCorner(ns, ns);
    mvx_m_ = m_m_.block(ns, 0, 4, ns);
    mxw_m_ = m_m_.block(0, ns + 4, ns, 4);
    mvv_m_ = m_m_.block<4, 4>(ns, ns);
    mvw_m_ = m_m_.block<4, 4>(ns, ns + 4);
  }
  p_ = Eigen::MatrixXd::Zero(kPositionRows, ns);
  p_(0, model::state::roll) = std::sqrt(s.roll_weight) / s.roll_max;
  p_(1, model::state::heave) = std::sqrt(s.heave_weight) / s.heave_max;
  p_(2, model::state::pitch) = std::sqrt(s.pitch_weight) / s.pitch_max;
  p_.block<4, model::kPositions>(3, 0) = std::sqrt(s.travel_weight) / s.travel_max * car.deflection_map();
  position_hessian_ = 2.0 * p_.transpose() * p_;
}

void MpcPredictionModel::period_model(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                      bool lag, Eigen::MatrixXd& ad, Eigen::MatrixXd& bv, Eigen::MatrixXd& bw,
                                      Eigen::MatrixXd& m) const {
  const MpcCostSettings& s = settings_;
  const bool wk = s.comfort_weighting == ComfortWeighting::wk;
  const int force = model::kStates, filter = force + (lag ? 4 : 0), ns = filter + (wk ? 4 : 0);
  const int nz = ns + 8;  // z = [s; v; w]
  // Continuous generator of s with the held inputs [v; w]: without lag v acts on the car at once; with it
  // the valve's force f follows v, f_dot = (v - f) / tau.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(ns, ns), held = Eigen::MatrixXd::Zero(ns, 8);
  a.topLeftCorner<model::kStates, model::kStates>() = car.A();
  held.block<model::kStates, 4>(0, 4) = car.B1();
  if (lag) {
    a.block<model::kStates, 4>(0, force) = car.B2();
    a.block<4, 4>(force, force) = -Eigen::Matrix4d::Identity() / damper_.time_constant;
    held.block<4, 4>(force, 0) = Eigen::Matrix4d::Identity() / damper_.time_constant;
  } else {
    held.block<model::kStates, 4>(0, 0) = car.B2();
  }
  // Heave acceleration a = Ca x + Da F + D1a w, F the force beyond the linear part (v, or the valve's f).
  const model::OutputMap z = car.performance_outputs();
  const int acc = z.row("heave_acceleration");
  Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(nz);
  h.head<model::kStates>() = z.C.row(acc);
  h.segment<4>(lag ? force : ns) = z.D2.row(acc);
  h.tail<4>() = z.D1.row(acc);
  if (wk) {
    // The W_k shaping filter driven by the acceleration; the comfort term is its output.
    const model::WkStateSpace f = model::wk_shaping_filter();
    a.block(filter, 0, 4, ns) = f.b * h.head(ns);
    a.block<4, 4>(filter, filter) = f.A;
    held.middleRows<4>(filter) = f.b * h.tail<8>();
    h.setZero();
    h.segment<4>(filter) = f.c;
  }
  if (!lag && !wk && damper_.law == DamperForceLaw::linear) {
    ad = discrete.Ad;  // the caller's discretisation of the same car
    bv = discrete.B2d;
    bw = discrete.B1d;
  } else {
    Eigen::MatrixXd bd;
    model::zero_order_hold(a, held, discrete.ts, ad, bd);
    bv = bd.leftCols(4);
    bw = bd.rightCols(4);
  }
  const double wa = s.heave_acceleration_weight / (s.heave_acceleration_max * s.heave_acceleration_max);
  auto period_weight = [&](const Eigen::RowVectorXd& row) -> Eigen::MatrixXd {
    if (s.acceleration_cost == AccelerationCost::integrated)
      return model::period_mean_square(a, held, row, discrete.ts);
    return row.transpose() * row;
  };
  m = wa * period_weight(h);
  // Road holding: the dynamic tyre load kt (z_r - z_us) of each corner over its static load.
  if (s.tyre_load_weight > 0.0) {
    const model::CornerValues load = car.parameters().static_tyre_load();
    for (int c = 0; c < 4; ++c) {
      const double kt = car.parameters().axle(c).tyre_stiffness / load[static_cast<std::size_t>(c)];
      Eigen::RowVectorXd tyre = Eigen::RowVectorXd::Zero(nz);
      tyre(model::state::wheel_fl + c) = -kt;
      tyre(ns + 4 + c) = kt;
      m += s.tyre_load_weight * period_weight(tyre);
    }
  }
}

void MpcPredictionModel::build_condensed() {
  condense_over(block_lengths_, ad_, bv_, bw_, m_, h0_, fx_, fw_);
  const int nv = variables();
  fw_held_ = Eigen::MatrixXd::Zero(nv, 4);
  for (int j = 0; j < settings_.horizon; ++j) fw_held_ += fw_.middleCols(4 * j, 4);
  h0_held_ = Eigen::MatrixXd::Zero(nv, 4);
  for (int b = 0; b < blocks(); ++b) h0_held_ += h0_.middleCols(4 * b, 4);
  if (settings_.scheduling == MpcScheduling::predicted) {
    const std::vector<int> periods(static_cast<std::size_t>(settings_.horizon), 1);
    if (moving_valve_)
      condense_over(periods, ad_m_, bv_m_, bw_m_, m_m_, h0_period_, fx_period_, fw_period_);
    else
      condense_over(periods, ad_, bv_, bw_, m_, h0_period_, fx_period_, fw_period_);
    fw_period_held_ = Eigen::MatrixXd::Zero(4 * settings_.horizon, 4);
    for (int j = 0; j < settings_.horizon; ++j) fw_period_held_ += fw_period_.middleCols(4 * j, 4);
  }
}

void MpcPredictionModel::condense_over(const std::vector<int>& lengths, const Eigen::MatrixXd& ad,
                                       const Eigen::MatrixXd& bv, const Eigen::MatrixXd& bw,
                                       const Eigen::MatrixXd& m, Eigen::MatrixXd& h0, Eigen::MatrixXd& fx,
                                       Eigen::MatrixXd& fw) const {
  // Condensed, phi-free: over the horizon z_j = [s_j; v_j; w_j] = Zx s0 + Zv V + Zw W, with V the moves'
  // forces (v_j = diag(phi) u_b(j) over the blocks of `lengths`) and W the road sequence, and the positions
  // P s_{j+1}. Then J = V' (sum Zv' M Zv) V + 2 V' sum Zv' M (Zx s0 + Zw W) + const. M is used as it is,
  // not through a factor: its eigenvalues span many decades (tyre loads against the valve's force), and a
  // factor cut at rounding level would drop part of the comfort term.
  const int ns = states_, n = settings_.horizon, nz = ns + 8, nw = 4 * n;
  const int nv = 4 * static_cast<int>(lengths.size());
  h0 = Eigen::MatrixXd::Zero(nv, nv);
  fx = Eigen::MatrixXd::Zero(nv, ns);
  fw = Eigen::MatrixXd::Zero(nv, nw);
  Eigen::MatrixXd xx = Eigen::MatrixXd::Identity(ns, ns), xv = Eigen::MatrixXd::Zero(ns, nv),
                  xw = Eigen::MatrixXd::Zero(ns, nw);
  Eigen::MatrixXd zx = Eigen::MatrixXd::Zero(nz, ns), zv(nz, nv), zw(nz, nw);
  const Eigen::MatrixXd pp = p_.transpose() * p_;
  int block = 0, left_in_block = lengths[0];
  for (int j = 0; j < n; ++j) {
    if (left_in_block == 0) left_in_block = lengths[static_cast<std::size_t>(++block)];
    --left_in_block;
    zx.topRows(ns) = xx;
    zv.setZero();
    zv.topRows(ns) = xv;
    zv.block(ns, 4 * block, 4, 4).setIdentity();
    zw.setZero();
    zw.topRows(ns) = xw;
    zw.block(ns + 4, 4 * j, 4, 4).setIdentity();
    const Eigen::MatrixXd mzv = m * zv;
    h0 += 2.0 * zv.transpose() * mzv;
    fx += 2.0 * mzv.transpose() * zx;
    fw += 2.0 * mzv.transpose() * zw;
    xx = ad * xx;
    xv = ad * xv;
    xv.middleCols(4 * block, 4) += bv;
    xw = ad * xw;
    xw.middleCols(4 * j, 4) += bw;
    const Eigen::MatrixXd pxv = pp * xv;
    h0 += 2.0 * xv.transpose() * pxv;
    fx += 2.0 * pxv.transpose() * xx;
    fw += 2.0 * pxv.transpose() * xw;
  }
  h0 = 0.5 * (h0 + h0.transpose()).eval();
}

bool MpcPredictionModel::scheduling(const model::StateVector& x, model::CornerVector& phi) const noexcept {
  if (!x.allFinite()) {
    phi.setZero();
    return false;
  }
  const model::CornerVector rate = car_->deflection_rate(x);
  const double m = settings_.max_deflection_rate;
  if (damper_.law == DamperForceLaw::linear) {
    for (int c = 0; c < 4; ++c) phi(c) = std::fmin(std::fmax(rate(c), -m), m);
    return true;
  }
  const model::CornerVector deflection = car_->deflection(x);
  for (int c = 0; c < 4; ++c)
    phi(c) = damper_.authority(deflection(c), std::fmin(std::fmax(rate(c), -m), m), er_gain_);
  return true;
}

void MpcPredictionModel::prediction_state(const model::StateVector& x,
                                          const model::CornerVector& damping_in_force,
                                          const model::CornerVector& comfort_filter,
                                          const model::CornerVector& phi,
                                          Eigen::Ref<Eigen::VectorXd> s) const noexcept {
  s.head<model::kStates>() = x;
  if (moving_valve_)
    s.segment<4>(force_state_) = damping_in_force - linear_damping_;
  else if (filter_state_ > force_state_)
    s.segment<4>(force_state_) = phi.cwiseProduct(damping_in_force - linear_damping_);
  if (states_ > filter_state_) s.tail<4>() = comfort_filter;
}

void MpcPredictionModel::advance_comfort_filter(State s, const model::CornerVector& phi,
                                                const model::CornerVector& delta_c,
                                                const model::CornerVector& w,
                                                model::CornerVector& comfort_filter) const noexcept {
  if (states_ == filter_state_) return;
  if (moving_valve_) {
    const model::CornerVector v = held_force(phi, s.segment<4>(force_state_), delta_c);
    comfort_filter.noalias() = ad_m_.bottomRows<4>() * s;
    comfort_filter.noalias() += bv_m_.bottomRows<4>() * v;
    comfort_filter.noalias() += bw_m_.bottomRows<4>() * w;
    return;
  }
  const model::CornerVector v = phi.cwiseProduct(delta_c + nominal_offset_);
  comfort_filter.noalias() = ad_.bottomRows<4>() * s;
  comfort_filter.noalias() += bv_.bottomRows<4>() * v;
  comfort_filter.noalias() += bw_.bottomRows<4>() * w;
}

void MpcPredictionModel::advance_valve(model::CornerVector& damping_in_force,
                                       const model::CornerVector& command) const noexcept {
  damping_in_force = valve_decay_ * damping_in_force + (1.0 - valve_decay_) * command;
}

void MpcPredictionModel::schedule_along_plan(State s0, const Eigen::VectorXd& plan, const RoadSequence& road,
                                             SchedulingSequence& phi, Eigen::VectorXd& s,
                                             Eigen::VectorXd& next) const noexcept {
  // The plan's move of period j + 1 is the one of period j now (the plan of the last step, shifted);
  // past its end the last move is held.
  s = s0;
  const int n = settings_.horizon;
  int block = 0, left_in_block = block_lengths_[0] - 1;  // period 0 of the plan is behind us
  for (int j = 0; j < n; ++j) {
    while (left_in_block == 0 && block + 1 < blocks())
      left_in_block = block_lengths_[static_cast<std::size_t>(++block)];
    if (left_in_block > 0) --left_in_block;
    model::StateVector x = s.head<model::kStates>();
    model::CornerVector pj;
    scheduling(x, pj);
    phi.col(j) = pj;
    if (j + 1 == n) break;
    if (moving_valve_) {
      const model::CornerVector damping = s.segment<4>(force_state_);
      const model::CornerVector move = plan.segment<4>(4 * block);
      next.noalias() = ad_m_ * s;
      next.noalias() += bv_m_ * held_force(pj, damping, move);
      next.noalias() += bw_m_ * road.col(j);
      model::CornerVector lagged = damping;  // beyond c_lin, as its command move + c_nom - c_lin
      advance_valve(lagged, move + nominal_offset_);
      next.segment<4>(force_state_) = lagged;
    } else {
      const model::CornerVector v = pj.cwiseProduct(plan.segment<4>(4 * block) + nominal_offset_);
      next.noalias() = ad_ * s;
      next.noalias() += bv_ * v;
      next.noalias() += bw_ * road.col(j);
    }
    s.swap(next);
  }
}

solver::OcpQp MpcPredictionModel::make_qp() const {
  const int n = settings_.horizon;
  solver::OcpQp qp(solver::QpDimensions{n, states_, 4});
  const Eigen::MatrixXd qa = 2.0 * mxx_;
  const Eigen::MatrixXd& qp_pos = position_hessian_;
  for (int k = 0; k < n; ++k) {
    qp.A[k] = ad_;
    qp.Q[k] = k == 0 ? qa : Eigen::MatrixXd(qa + qp_pos);
    qp.lbu[k] = lower_;
    qp.ubu[k] = upper_;
  }
  qp.Q[n] = qp_pos;
  qp.q[n].setZero();
  const model::CornerVector zero = model::CornerVector::Zero();
  update(qp, Eigen::VectorXd::Zero(states_), zero, zero);
  return qp;
}

namespace {
/// The stage terms of period k with road w and the held nominal force vo: q = 2 (Mxw w + Mvx' vo),
/// r = 2 D (Mvw w + Mvv vo), b = Bw w + Bv vo.
template <typename Road>
void fill_road_terms(solver::OcpQp& qp, int k, const Road& w, const model::CornerVector& phi,
                     const model::CornerVector& vo, const Eigen::MatrixXd& mxw, const Eigen::MatrixXd& mvx,
                     const MpcPredictionModel::CornerMatrix& mvw, const MpcPredictionModel::CornerMatrix& mvv,
                     const Eigen::MatrixXd& bw, const Eigen::MatrixXd& bv) noexcept {
  qp.q[k].noalias() = 2.0 * mxw * w;
  qp.q[k].noalias() += 2.0 * mvx.transpose() * vo;
  qp.r[k].noalias() = 2.0 * phi.cwiseProduct(mvw * w + mvv * vo);
  qp.b[k].noalias() = bw * w;
  qp.b[k].noalias() += bv * vo;
}
}  // namespace

void MpcPredictionModel::update(solver::OcpQp& qp, State s, const RoadSequence& road,
                                const model::CornerVector& phi) const noexcept {
  update(qp, s, model::CornerVector(road.col(0)), phi);
  const model::CornerVector vo = nominal_force(phi);
  for (int k = 1; k < settings_.horizon; ++k)
    fill_road_terms(qp, k, road.col(k), phi, vo, mxw_, mvx_, mvw_, mvv_, bw_, bv_);
}

void MpcPredictionModel::update(solver::OcpQp& qp, State s, const RoadSequence& road,
                                const SchedulingSequence& phi) const noexcept {
  qp.x0 = s;
  if (moving_valve_) {
    update_moving_valve(qp, road, phi);
    return;
  }
  for (int k = 0; k < settings_.horizon; ++k) {
    const model::CornerVector pk = phi.col(k);
    qp.B[k].noalias() = bv_ * pk.asDiagonal();
    qp.R[k] = 2.0 * pk.asDiagonal() * mvv_ * pk.asDiagonal() + 2.0 * CornerMatrix(qu_.asDiagonal());
    qp.S[k].noalias() = 2.0 * pk.asDiagonal() * mvx_;
    fill_road_terms(qp, k, road.col(k), pk, nominal_force(pk), mxw_, mvx_, mvw_, mvv_, bw_, bv_);
  }
}

void MpcPredictionModel::update_moving_valve(solver::OcpQp& qp, const RoadSequence& road,
                                             const SchedulingSequence& phi) const noexcept {
  // Stage k in (s, delta_c), s = [x; d; filter] with d the lagged damping beyond c_lin: the car sees the
  // held force v = Pd d + Pu delta_c + v0 (Pd = beta diag(phi), Pu = (1 - beta) diag(phi), v0 = Pu
  // (c_nom - c_lin)) and d+ = a d + (1 - a) (delta_c + c_nom - c_lin). The stage cost is
  // [s; v; w]' M [s; v; w] with M the car's (zero at d), the positions' from the second stage on.
  const double a = valve_decay_, beta = valve_mean_;
  const int d = force_state_, n = settings_.horizon;
  for (int k = 0; k < n; ++k) {
    const model::CornerVector pk = phi.col(k), pd = beta * pk, pu = (1.0 - beta) * pk;
    const model::CornerVector v0 = pu.cwiseProduct(nominal_offset_);
    const model::CornerVector w = road.col(k);
    Eigen::MatrixXd& A = qp.A[k];
    A = ad_m_;
    A.middleCols<4>(d).noalias() = bv_m_ * pd.asDiagonal();
    A.block<4, 4>(d, d) = a * CornerMatrix::Identity();
    qp.B[k].noalias() = bv_m_ * pu.asDiagonal();
    qp.B[k].middleRows<4>(d) = (1.0 - a) * CornerMatrix::Identity();
    qp.b[k].noalias() = bw_m_ * w;
    qp.b[k].noalias() += bv_m_ * v0;
    qp.b[k].segment<4>(d) = (1.0 - a) * nominal_offset_;
    // Q = 2 (Mxx + E Pd Mvx + Mvx' Pd E' + E Pd Mvv Pd E'), E the valve's columns.
    // 2 Pd Mvx once, in a buffer on the stack (the prediction state has at most kMaxPredictionStates).
    const Eigen::Matrix<double, 4, Eigen::Dynamic, 0, 4, kMaxPredictionStates> pd_mvx =
        2.0 * pd.asDiagonal() * mvx_m_;
    Eigen::MatrixXd& Q = qp.Q[k];
    Q = 2.0 * mxx_m_;
    Q.middleRows<4>(d) += pd_mvx;
    Q.middleCols<4>(d) += pd_mvx.transpose();
    Q.block<4, 4>(d, d) += 2.0 * pd.asDiagonal() * mvv_m_ * pd.asDiagonal();
    if (k > 0) Q += position_hessian_;
    qp.S[k].noalias() = 2.0 * pu.asDiagonal() * mvx_m_;
    qp.S[k].middleCols<4>(d) += 2.0 * pu.asDiagonal() * mvv_m_ * pd.asDiagonal();
    qp.R[k] = 2.0 * pu.asDiagonal() * mvv_m_ * pu.asDiagonal() + 2.0 * CornerMatrix(qu_.asDiagonal());
    const model::CornerVector vw = mvw_m_ * w + mvv_m_ * v0;
    qp.q[k].noalias() = 2.0 * mxw_m_ * w;
    qp.q[k].noalias() += 2.0 * mvx_m_.transpose() * v0;
    qp.q[k].segment<4>(d) += 2.0 * pd.cwiseProduct(vw);
    qp.r[k] = 2.0 * pu.cwiseProduct(vw);
  }
}

model::CornerVector MpcPredictionModel::held_force(const model::CornerVector& phi,
                                                   const model::CornerVector& damping,
                                                   const model::CornerVector& delta_c) const noexcept {
  return phi.cwiseProduct(valve_mean_ * damping + (1.0 - valve_mean_) * (delta_c + nominal_offset_));
}

void MpcPredictionModel::update(solver::OcpQp& qp, State s, const model::CornerVector& w,
                                const model::CornerVector& phi) const noexcept {
  // With v = D u, D = diag(phi): Q = 2 Mxx (constant), S = 2 D Mvx, R = 2 D Mvv D + 2 Qu.
  const CornerMatrix r =
      2.0 * phi.asDiagonal() * mvv_ * phi.asDiagonal() + 2.0 * CornerMatrix(qu_.asDiagonal());
  const model::CornerVector vo = nominal_force(phi);
  qp.x0 = s;
  for (int k = 0; k < settings_.horizon; ++k) {
    qp.B[k].noalias() = bv_ * phi.asDiagonal();
    qp.R[k] = r;
    qp.S[k].noalias() = 2.0 * phi.asDiagonal() * mvx_;
    fill_road_terms(qp, k, w, phi, vo, mxw_, mvx_, mvw_, mvv_, bw_, bv_);
  }
}

void MpcPredictionModel::finish_condensed_hessian(const model::CornerVector& phi,
                                                  Eigen::MatrixXd& H) const noexcept {
  // H = D H0 D + 2 Qu_b, D = blockdiag(diag(phi)): column by column, 4 x 4 blocks; a block move held for
  // l periods pays l times the per-period input weight.
  const int n = blocks();
  for (int jb = 0; jb < n; ++jb) {
    for (int jc = 0; jc < 4; ++jc) {
      const int j = 4 * jb + jc;
      const double rj = phi(jc);
      for (int ib = 0; ib < n; ++ib)
        H.col(j).segment<4>(4 * ib) = (rj * phi).cwiseProduct(h0_.col(j).segment<4>(4 * ib));
      H(j, j) += 2.0 * block_lengths_[static_cast<std::size_t>(jb)] * qu_(jc);
    }
  }
}

void MpcPredictionModel::finish_condensed_gradient(const model::CornerVector& phi,
                                                   Eigen::VectorXd& g) const noexcept {
  // V = D (U + U_nom): the held nominal force beyond the linear part adds H0 D U_nom = H0_held (phi o
  // (c_nom - c_lin)) before the row scaling by D.
  if (has_nominal_force_) g.noalias() += h0_held_ * nominal_force(phi);
  for (int ib = 0; ib < blocks(); ++ib) g.segment<4>(4 * ib).array() *= phi.array();
}

void MpcPredictionModel::condense(State s, const RoadSequence& road, const model::CornerVector& phi,
                                  Eigen::MatrixXd& H, Eigen::VectorXd& g) const noexcept {
  finish_condensed_hessian(phi, H);
  g.noalias() = fx_ * s;
  g.noalias() += fw_ * Eigen::Map<const Eigen::VectorXd>(road.data(), road.size());
  finish_condensed_gradient(phi, g);
}

void MpcPredictionModel::condense(State s, const RoadSequence& road, const SchedulingSequence& phi,
                                  Eigen::MatrixXd& H, Eigen::VectorXd& g,
                                  CondenseWorkspace& work) const noexcept {
  if (settings_.scheduling == MpcScheduling::frozen) {
    condense(s, road, model::CornerVector(phi.col(0)), H, g);
    return;
  }
  // Per period p the forces v_p = diag(phi_p) d_p, d_p the damping beyond c_lin the car sees over the
  // period: u_b(p) + c_nom - c_lin, or with a lagging valve its mean over the period, d = K U + d_free
  // (K: each block's step through the lag, 1 - beta a^m in the block, m periods from its start, beta
  // (1 - a^L) a^m after it; d_free,p = c_nom - c_lin + beta a^p (d_0 - c_nom + c_lin)). With
  // Dp = blockdiag(diag phi_p): H = K' Dp H0p Dp K + 2 Qu_b and g = K' Dp (Fxp s + Fwp W + H0p Dp d_free).
  // One backward pass over H0p's columns gives T = H0p Dp K (4N x 4B): a block's column is the sum of its
  // periods' phi-scaled columns less beta (G_start - G_end), G_q = sum_{p >= q} a^(p - q) phi_p H0p_p;
  // without lag (beta = 0) K is the expansion E. The rows of H and g come from T and the gradient the same
  // way.
  const int n = settings_.horizon, nb = blocks();
  const double a = valve_decay_, beta = valve_mean_;
  // The road: its value now held over the horizon (fw_period_held_), and its changes where it has any.
  const model::CornerVector w0 = road.col(0);
  work.gradient.noalias() = fx_period_ * s;
  work.gradient.noalias() += fw_period_held_ * w0;
  // Per corner with any: its columns of Fwp (every fourth) times its changes over the horizon.
  work.road_change = (road.colwise() - w0).transpose();
  for (int c = 0; c < 4; ++c) {
    if (work.road_change.col(c).isZero(0.0)) continue;
    const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> corner(
        fw_period_.data() + 4 * n * c, 4 * n, n, Eigen::OuterStride<>(16 * n));
    work.gradient.noalias() += corner * work.road_change.col(c);
  }
  work.t.setZero();
  if (moving_valve_) work.tail.setZero();
  for (int b = nb - 1, p = n - 1; b >= 0; --b) {
    if (moving_valve_) work.tail_end = work.tail;
    for (int l = 0; l < block_lengths_[static_cast<std::size_t>(b)]; ++l, --p) {
      for (int c = 0; c < 4; ++c) {
        const double f = phi(c, p);
        const double* column = h0_period_.col(4 * p + c).data();
        double* sum = work.t.col(4 * b + c).data();
        if (moving_valve_) {
          // Both sums in one read of the column.
          double* tail = work.tail.col(c).data();
          for (int i = 0; i < 4 * n; ++i) {
            const double v = f * column[i];
            sum[i] += v;
            tail[i] = a * tail[i] + v;
          }
        } else {
          for (int i = 0; i < 4 * n; ++i) sum[i] += f * column[i];
        }
      }
    }
    for (int c = 0; c < 4; ++c) {
      // H0p Dp d_free, its constant part: c_nom - c_lin times the block's sum.
      if (has_nominal_force_ || moving_valve_) work.gradient += nominal_offset_(c) * work.t.col(4 * b + c);
      if (moving_valve_) work.t.col(4 * b + c) -= beta * (work.tail.col(c) - work.tail_end.col(c));
    }
  }
  if (moving_valve_) {
    // ... and the valve's damping now decaying towards it: beta (d_0 - c_nom + c_lin) G_0.
    for (int c = 0; c < 4; ++c)
      work.gradient += beta * (s(force_state_ + c) - nominal_offset_(c)) * work.tail.col(c);
  }
  // The rows: each block's periods, each row scaled by its phi, less beta times the geometric rows'. T's rows
  // are read as the columns of its transpose, and H (symmetric) is written by columns.
  work.t_rows = work.t.transpose();
  g.setZero();
  H.setZero();
  work.row_tail.setZero();
  model::CornerVector gradient_tail = model::CornerVector::Zero();
  for (int b = nb - 1, p = n - 1; b >= 0; --b) {
    work.row_end = work.row_tail;
    const model::CornerVector gradient_end = gradient_tail;
    for (int l = 0; l < block_lengths_[static_cast<std::size_t>(b)]; ++l, --p) {
      for (int c = 0; c < 4; ++c) {
        const double f = phi(c, p);
        H.col(4 * b + c) += f * work.t_rows.col(4 * p + c);
        g(4 * b + c) += f * work.gradient(4 * p + c);
        if (moving_valve_) {
          work.row_tail.col(c) = a * work.row_tail.col(c) + f * work.t_rows.col(4 * p + c);
          gradient_tail(c) = a * gradient_tail(c) + f * work.gradient(4 * p + c);
        }
      }
    }
    for (int c = 0; c < 4; ++c) {
      if (moving_valve_) {
        H.col(4 * b + c) -= beta * (work.row_tail.col(c) - work.row_end.col(c));
        g(4 * b + c) -= beta * (gradient_tail(c) - gradient_end(c));
      }
      H(4 * b + c, 4 * b + c) += 2.0 * block_lengths_[static_cast<std::size_t>(b)] * qu_(c);
    }
  }
}

MpcPredictionModel::CondenseWorkspace MpcPredictionModel::make_condense_workspace() const {
  const int n = settings_.horizon;
  const bool predicted = settings_.scheduling == MpcScheduling::predicted;
  CondenseWorkspace w;
  w.t = Eigen::MatrixXd::Zero(predicted ? 4 * n : 0, predicted ? variables() : 0);
  w.gradient = Eigen::VectorXd::Zero(predicted ? 4 * n : 0);
  const int valve = moving_valve_ ? 1 : 0;
  w.tail = Eigen::MatrixXd::Zero(valve * 4 * n, 4 * valve);
  w.tail_end = w.tail;
  w.road_change = Eigen::MatrixXd::Zero(predicted ? n : 0, predicted ? 4 : 0);
  w.t_rows = Eigen::MatrixXd::Zero(predicted ? variables() : 0, predicted ? 4 * n : 0);
  w.row_tail = Eigen::MatrixXd::Zero(predicted ? variables() : 0, predicted ? 4 : 0);
  w.row_end = w.row_tail;
  return w;
}

void MpcPredictionModel::condense(State s, const model::CornerVector& w, const model::CornerVector& phi,
                                  Eigen::MatrixXd& H, Eigen::VectorXd& g) const noexcept {
  finish_condensed_hessian(phi, H);
  g.noalias() = fx_ * s;
  g.noalias() += fw_held_ * w;
  finish_condensed_gradient(phi, g);
}

}  // namespace semiactive::control
