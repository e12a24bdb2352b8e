#include "semiactive/model/discretisation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

namespace semiactive::model {

void zero_order_hold(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double ts, Eigen::MatrixXd& Ad,
                     Eigen::MatrixXd& Bd) {
  if (!(std::isfinite(ts) && ts > 0.0)) {
    throw std::invalid_argument("sampling period must be a finite number > 0 s, got " + std::to_string(ts));
  }
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = A * ts;
  augmented.topRightCorner(n, m) = B * ts;
  const Eigen::MatrixXd exponential = augmented.exp();
  Ad = exponential.topLeftCorner(n, n);
  Bd = exponential.topRightCorner(n, m);
}

DiscreteModel discretise(const FullCarModel& model, double ts, MeasurementSet set) {
  Eigen::MatrixXd inputs(kStates, kRoadInputs + kDamperInputs);
  inputs << model.B1(), model.B2();
  Eigen::MatrixXd ad, bd;
  zero_order_hold(model.A(), inputs, ts, ad, bd);
  DiscreteModel d;
  d.ts = ts;
  d.Ad = ad;
  d.B1d = bd.leftCols<kRoadInputs>();
  d.B2d = bd.rightCols<kDamperInputs>();
  d.measurements = model.measurements(set);
  return d;
}

}  // namespace semiactive::model
