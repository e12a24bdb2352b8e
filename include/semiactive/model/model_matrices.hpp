#pragma once
/// The model's matrices by name, in the order `semiactive model --json` and semiactive.model() give them:
/// the continuous A, B1, B2 (x_dot = A x + B1 w + B2 u, full_car_model.hpp), the measurement C, D1, D2 and
/// the zero-order-hold Ad, B1d, B2d at the discrete model's period.
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "semiactive/model/discretisation.hpp"

namespace semiactive::model {

struct NamedMatrix {
  std::string_view name;
  Eigen::MatrixXd value;
};

std::vector<NamedMatrix> model_matrices(const FullCarModel& car, const DiscreteModel& discrete);

}  // namespace semiactive::model
