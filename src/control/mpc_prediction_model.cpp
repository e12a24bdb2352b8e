#include "semiactive/control/mpc_prediction_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "semiactive/model/sampled_data_cost.hpp"

namespace semiactive::control {

namespace {
constexpr int kComfort = model::kStates + 8;  // z = [x; v; w]: 22
constexpr int kPositionRows = 7;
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

MpcPredictionModel::MpcPredictionModel(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                       const MpcCostSettings& settings)
    : car_(&car),
      discrete_(discrete),
      settings_(settings),
      bounds_(model::DampingBounds::of(car.parameters())) {
  validate(settings_);
  const MpcCostSettings& s = settings_;
  const int n = s.horizon;
  block_lengths_ = input_block_lengths(n, s.input_blocks == 0 ? n : s.input_blocks);
  lower_ = model::CornerVector::Constant(bounds_.c_min) - bounds_.nominal;
  upper_ = model::CornerVector::Constant(bounds_.c_max) - bounds_.nominal;
  const double range = bounds_.c_max - bounds_.c_min;
  qu_ = model::CornerVector::Constant(s.input_weight / (range * range));

  // Comfort: heave acceleration a = [Ca Da D1a] [x; v; w], weighted xi1 / a_max^2.
  const model::OutputMap z = car.performance_outputs();
  const int a = z.row("heave_acceleration");
  Eigen::RowVectorXd h(kComfort);
  h << z.C.row(a), z.D2.row(a), z.D1.row(a);
  const double wa = s.heave_acceleration_weight / (s.heave_acceleration_max * s.heave_acceleration_max);
  Eigen::MatrixXd held(model::kStates, 8);
  held << car.B2(), car.B1();
  auto period_weight = [&](const Eigen::RowVectorXd& row) -> Eigen::MatrixXd {
    if (s.acceleration_cost == AccelerationCost::integrated)
      return model::period_mean_square(car.A(), held, row, discrete.ts);
    return row.transpose() * row;
  };
  m_ = wa * period_weight(h);
  // Road holding: the dynamic tyre load kt (z_r - z_us) of each corner over its static load.
  if (s.tyre_load_weight > 0.0) {
    const model::CornerValues load = car.parameters().static_tyre_load();
    for (int c = 0; c < 4; ++c) {
      const double kt = car.parameters().axle(c).tyre_stiffness / load[static_cast<std::size_t>(c)];
      Eigen::RowVectorXd tyre = Eigen::RowVectorXd::Zero(kComfort);
      tyre(model::state::wheel_fl + c) = -kt;
      tyre(model::kStates + 4 + c) = kt;
      m_ += s.tyre_load_weight * period_weight(tyre);
    }
  }
  mxx_ = m_.topLeftCorner<model::kStates, model::kStates>();
  mvx_ = m_.block<4, model::kStates>(model::kStates, 0);
  mxw_ = m_.block<model::kStates, 4>(0, model::kStates + 4);
  mvv_ = m_.block<4, 4>(model::kStates, model::kStates);
  mvw_ = m_.block<4, 4>(model::kStates, model::kStates + 4);

  p_.setZero();
  p_(0, model::state::roll) = std::sqrt(s.roll_weight) / s.roll_max;
  p_(1, model::state::heave) = std::sqrt(s.heave_weight) / s.heave_max;
  p_(2, model::state::pitch) = std::sqrt(s.pitch_weight) / s.pitch_max;
  p_.bottomLeftCorner<4, model::kPositions>() =
      std::sqrt(s.travel_weight) / s.travel_max * car.deflection_map();

  // Condensed, rho-free: stack the weighted outputs z = Zx x0 + Zv V + Zw W over the horizon, with V the
  // block forces beyond nominal (v_j = diag(rho) u_b(j)) and W the road sequence; the comfort term of a
  // period as rows G z_j with G'G = M. Then J = V'Zv'Zv V + 2 V'Zv'(Zx x0 + Zw W) + const.
  const Eigen::MatrixXd g = model::psd_factor(m_);
  const auto gx = g.leftCols(model::kStates), gv = g.middleCols(model::kStates, 4), gw = g.rightCols(4);
  const int per_stage = kComfort + kPositionRows, rows = per_stage * n, nv = variables(), nw = 4 * n;
  Eigen::MatrixXd zx = Eigen::MatrixXd::Zero(rows, model::kStates), zv = Eigen::MatrixXd::Zero(rows, nv),
                  zw = Eigen::MatrixXd::Zero(rows, nw);
  Eigen::MatrixXd xx = Eigen::MatrixXd::Identity(model::kStates, model::kStates),
                  xv = Eigen::MatrixXd::Zero(model::kStates, nv),
                  xw = Eigen::MatrixXd::Zero(model::kStates, nw);
  int block = 0, left_in_block = block_lengths_[0];
  for (int j = 0; j < n; ++j) {
    if (left_in_block == 0) left_in_block = block_lengths_[++block];
    --left_in_block;
    const int r = per_stage * j;
    zx.middleRows(r, kComfort) = gx * xx;
    zv.middleRows(r, kComfort) = gx * xv;
    zv.block(r, 4 * block, kComfort, 4) += gv;
    zw.middleRows(r, kComfort) = gx * xw;
    zw.block(r, 4 * j, kComfort, 4) += gw;
    xx = discrete.Ad * xx;
    xv = discrete.Ad * xv;
    xv.middleCols(4 * block, 4) += discrete.B2d;
    xw = discrete.Ad * xw;
    xw.middleCols(4 * j, 4) += discrete.B1d;
    zx.middleRows(r + kComfort, kPositionRows) = p_ * xx;
    zv.middleRows(r + kComfort, kPositionRows) = p_ * xv;
    zw.middleRows(r + kComfort, kPositionRows) = p_ * xw;
  }
  h0_ = 2.0 * zv.transpose() * zv;
  fx_ = 2.0 * zv.transpose() * zx;
  fw_ = 2.0 * zv.transpose() * zw;
  fw_held_ = Eigen::MatrixXd::Zero(nv, 4);
  for (int j = 0; j < n; ++j) fw_held_ += fw_.middleCols(4 * j, 4);
}

bool MpcPredictionModel::scheduling(const model::StateVector& x, model::CornerVector& rho) const noexcept {
  if (!x.allFinite()) {
    rho.setZero();
    return false;
  }
  rho = car_->deflection_rate(x);
  const double m = settings_.max_deflection_rate;
  for (int c = 0; c < 4; ++c) rho(c) = std::fmin(std::fmax(rho(c), -m), m);
  return true;
}

solver::OcpQp MpcPredictionModel::make_qp() const {
  const int n = settings_.horizon;
  solver::OcpQp qp(solver::QpDimensions{n, model::kStates, 4});
  const model::StateMatrix qa = 2.0 * mxx_;
  const model::StateMatrix qp_pos = 2.0 * p_.transpose() * p_;
  for (int k = 0; k < n; ++k) {
    qp.A[k] = discrete_.Ad;
    qp.Q[k] = k == 0 ? qa : model::StateMatrix(qa + qp_pos);
    qp.lbu[k] = lower_;
    qp.ubu[k] = upper_;
  }
  qp.Q[n] = qp_pos;
  qp.q[n].setZero();
  const model::CornerVector zero = model::CornerVector::Zero();
  update(qp, model::StateVector::Zero().eval(), zero, zero);
  return qp;
}

namespace {
/// The stage terms of period k with road w: q = 2 Mxw w, r = 2 D Mvw w, b = B1d w.
template <typename Road>
void fill_road_terms(solver::OcpQp& qp, int k, const Road& w, const model::CornerVector& rho,
                     const MpcPredictionModel::StateCornerMatrix& mxw,
                     const MpcPredictionModel::CornerMatrix& mvw, const model::DiscreteModel& d) noexcept {
  qp.q[k].noalias() = 2.0 * mxw * w;
  qp.r[k].noalias() = 2.0 * rho.cwiseProduct(mvw * w);
  qp.b[k].noalias() = d.B1d * w;
}
}  // namespace

void MpcPredictionModel::update(solver::OcpQp& qp, const model::StateVector& x, const RoadSequence& road,
                                const model::CornerVector& rho) const noexcept {
  update(qp, x, model::CornerVector(road.col(0)), rho);
  for (int k = 1; k < settings_.horizon; ++k) fill_road_terms(qp, k, road.col(k), rho, mxw_, mvw_, discrete_);
}

void MpcPredictionModel::update(solver::OcpQp& qp, const model::StateVector& x, const model::CornerVector& w,
                                const model::CornerVector& rho) const noexcept {
  // With v = D u, D = diag(rho): Q = 2 Mxx (constant), S = 2 D Mvx, R = 2 D Mvv D + 2 Qu.
  const CornerMatrix r =
      2.0 * rho.asDiagonal() * mvv_ * rho.asDiagonal() + 2.0 * CornerMatrix(qu_.asDiagonal());
  const InputStateMatrix s = 2.0 * rho.asDiagonal() * mvx_;
  const model::InputMatrix b = discrete_.B2d * rho.asDiagonal();
  qp.x0 = x;
  for (int k = 0; k < settings_.horizon; ++k) {
    qp.B[k] = b;
    qp.R[k] = r;
    qp.S[k] = s;
    fill_road_terms(qp, k, w, rho, mxw_, mvw_, discrete_);
  }
}

void MpcPredictionModel::finish_condensed_hessian(const model::CornerVector& rho,
                                                  Eigen::MatrixXd& H) const noexcept {
  // H = D H0 D + 2 Qu_b, D = blockdiag(diag(rho)): column by column, 4 x 4 blocks; a block move held for
  // l periods pays l times the per-period input weight.
  const int n = blocks();
  for (int jb = 0; jb < n; ++jb) {
    for (int jc = 0; jc < 4; ++jc) {
      const int j = 4 * jb + jc;
      const double rj = rho(jc);
      for (int ib = 0; ib < n; ++ib)
        H.col(j).segment<4>(4 * ib) = (rj * rho).cwiseProduct(h0_.col(j).segment<4>(4 * ib));
      H(j, j) += 2.0 * block_lengths_[static_cast<std::size_t>(jb)] * qu_(jc);
    }
  }
}

void MpcPredictionModel::condense(const model::StateVector& x, const RoadSequence& road,
                                  const model::CornerVector& rho, Eigen::MatrixXd& H,
                                  Eigen::VectorXd& g) const noexcept {
  finish_condensed_hessian(rho, H);
  g.noalias() = fx_ * x;
  g.noalias() += fw_ * Eigen::Map<const Eigen::VectorXd>(road.data(), road.size());
  for (int ib = 0; ib < blocks(); ++ib) g.segment<4>(4 * ib).array() *= rho.array();
}

void MpcPredictionModel::condense(const model::StateVector& x, const model::CornerVector& w,
                                  const model::CornerVector& rho, Eigen::MatrixXd& H,
                                  Eigen::VectorXd& g) const noexcept {
  finish_condensed_hessian(rho, H);
  g.noalias() = fx_ * x;
  g.noalias() += fw_held_ * w;
  for (int ib = 0; ib < blocks(); ++ib) g.segment<4>(4 * ib).array() *= rho.array();
}

}  // namespace semiactive::control
