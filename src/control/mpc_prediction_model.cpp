#include "semiactive/control/mpc_prediction_model.hpp"

#include <cmath>

namespace semiactive::control {

MpcPredictionModel::MpcPredictionModel(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                                       const MpcCostSettings& settings)
    : car_(&car), discrete_(discrete), settings_(settings), bounds_(DampingBounds::of(car.parameters())) {
  validate(settings_);
  const MpcCostSettings& s = settings_;
  lower_ = model::CornerVector::Constant(bounds_.c_min) - bounds_.nominal;
  upper_ = model::CornerVector::Constant(bounds_.c_max) - bounds_.nominal;
  const double range = bounds_.c_max - bounds_.c_min;
  qu_ = model::CornerVector::Constant(s.input_weight / (range * range));

  const model::OutputMap z = car.performance_outputs();
  const int a = z.row("heave_acceleration");
  const double wa = std::sqrt(s.heave_acceleration_weight) / s.heave_acceleration_max;
  ca_ = wa * z.C.row(a);
  da_ = wa * z.D2.row(a);
  dwa_ = wa * z.D1.row(a);
  p_.setZero();
  p_(0, model::state::roll) = std::sqrt(s.roll_weight) / s.roll_max;
  p_(1, model::state::heave) = std::sqrt(s.heave_weight) / s.heave_max;
  p_(2, model::state::pitch) = std::sqrt(s.pitch_weight) / s.pitch_max;
  p_.bottomLeftCorner<4, model::kPositions>() =
      std::sqrt(s.travel_weight) / s.travel_max * car.deflection_map();

  // Condensed, rho-free: stack the weighted outputs z = Zx x0 + Zv v + Zw w over the horizon, with v the
  // damper forces beyond nominal (v_j = diag(rho) u_j). Then J = v'Zv'Zv v + 2 v'Zv'(Zx x0 + Zw w) + c.
  const int n = s.horizon, nv = 4 * n, rows = 8 * n;
  Eigen::MatrixXd zx = Eigen::MatrixXd::Zero(rows, model::kStates), zv = Eigen::MatrixXd::Zero(rows, nv),
                  zw = Eigen::MatrixXd::Zero(rows, 4);
  Eigen::MatrixXd xx = Eigen::MatrixXd::Identity(model::kStates, model::kStates),
                  xv = Eigen::MatrixXd::Zero(model::kStates, nv),
                  xw = Eigen::MatrixXd::Zero(model::kStates, 4);
  for (int j = 0; j < n; ++j) {
    const int r = 8 * j;
    zx.row(r) = ca_ * xx;
    zv.row(r) = ca_ * xv;
    zv.block(r, 4 * j, 1, 4) += da_;
    zw.row(r) = ca_ * xw + dwa_;
    xx = discrete.Ad * xx;
    xv = discrete.Ad * xv;
    xv.middleCols(4 * j, 4) += discrete.B2d;
    xw = discrete.Ad * xw + discrete.B1d;
    zx.middleRows(r + 1, 7) = p_ * xx;
    zv.middleRows(r + 1, 7) = p_ * xv;
    zw.middleRows(r + 1, 7) = p_ * xw;
  }
  h0_ = 2.0 * zv.transpose() * zv;
  fx_ = 2.0 * zv.transpose() * zx;
  fw_ = 2.0 * zv.transpose() * zw;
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
  const model::StateMatrix qa = 2.0 * ca_.transpose() * ca_;
  const model::StateMatrix qp_pos = 2.0 * p_.transpose() * p_;
  for (int k = 0; k < n; ++k) {
    qp.A[k] = discrete_.Ad;
    qp.Q[k] = k == 0 ? qa : model::StateMatrix(qa + qp_pos);
    qp.lbu[k] = lower_;
    qp.ubu[k] = upper_;
  }
  qp.Q[n] = qp_pos;
  qp.q[n].setZero();
  update(qp, model::StateVector::Zero(), model::CornerVector::Zero(), model::CornerVector::Zero());
  return qp;
}

void MpcPredictionModel::update(solver::OcpQp& qp, const model::StateVector& x, const model::CornerVector& w,
                                const model::CornerVector& rho) const noexcept {
  const RowCorner db = da_.cwiseProduct(rho.transpose());
  const double d = dwa_.dot(w);
  const CornerMatrix r = 2.0 * (db.transpose() * db) + 2.0 * CornerMatrix(qu_.asDiagonal());
  const InputStateMatrix s = 2.0 * db.transpose() * ca_;
  const model::StateVector q = 2.0 * d * ca_.transpose();
  const model::CornerVector rv = 2.0 * d * db.transpose();
  const model::InputMatrix b = discrete_.B2d * rho.asDiagonal();
  const model::StateVector bw = discrete_.B1d * w;
  qp.x0 = x;
  for (int k = 0; k < settings_.horizon; ++k) {
    qp.B[k] = b;
    qp.b[k] = bw;
    qp.R[k] = r;
    qp.S[k] = s;
    qp.q[k] = q;
    qp.r[k] = rv;
  }
}

void MpcPredictionModel::condense(const model::StateVector& x, const model::CornerVector& w,
                                  const model::CornerVector& rho, Eigen::MatrixXd& H,
                                  Eigen::VectorXd& g) const noexcept {
  // H = D H0 D + 2 Qu, g = D (Fx x + Fw w), D = blockdiag(diag(rho)): column by column, 4 x 4 blocks.
  const int n = horizon();
  for (int jb = 0; jb < n; ++jb) {
    for (int jc = 0; jc < 4; ++jc) {
      const int j = 4 * jb + jc;
      const double rj = rho(jc);
      for (int ib = 0; ib < n; ++ib)
        H.col(j).segment<4>(4 * ib) = (rj * rho).cwiseProduct(h0_.col(j).segment<4>(4 * ib));
      H(j, j) += 2.0 * qu_(jc);
    }
  }
  g.noalias() = fx_ * x;
  g.noalias() += fw_ * w;
  for (int ib = 0; ib < n; ++ib) g.segment<4>(4 * ib).array() *= rho.array();
}

}  // namespace semiactive::control
