#include "semiactive/observer/augmented_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace semiactive::observer {

AugmentedModel augment(const model::DiscreteModel& discrete, double lambda) {
  if (!std::isfinite(lambda) || lambda <= 0.0 || lambda > 1.0) {
    throw std::invalid_argument("observer: lambda must be in (0, 1], got " + std::to_string(lambda));
  }
  constexpr int n = model::kStates;
  AugmentedModel m;
  m.ts = discrete.ts;
  m.lambda = lambda;
  m.set = discrete.measurements.set;
  m.A.setZero();
  m.A.topLeftCorner<n, n>() = discrete.Ad;
  m.A.topRightCorner<n, model::kRoadInputs>() = discrete.B1d;
  m.A.bottomRightCorner<model::kRoadInputs, model::kRoadInputs>().diagonal().setConstant(lambda);
  m.B.setZero();
  m.B.topRows<n>() = discrete.B2d;
  m.C.leftCols<n>() = discrete.measurements.C;
  m.C.rightCols<model::kRoadInputs>() = discrete.measurements.D1;
  m.D = discrete.measurements.D2;
  m.state_names = model::FullCarModel::state_names();
  for (const std::string& r : model::FullCarModel::road_names()) m.state_names.push_back(r);
  m.measurement_names = discrete.measurements.names;
  return m;
}

double default_lambda(model::MeasurementSet set) {
  return set == model::MeasurementSet::slides ? 1.0 : 0.98;
}

}  // namespace semiactive::observer
