#include "semiactive/model/model_matrices.hpp"

namespace semiactive::model {

std::vector<NamedMatrix> model_matrices(const FullCarModel& car, const DiscreteModel& discrete) {
  return {{"A", car.A()},
          {"B1", car.B1()},
          {"B2", car.B2()},
          {"C", discrete.measurements.C},
          {"D1", discrete.measurements.D1},
          {"D2", discrete.measurements.D2},
          {"Ad", discrete.Ad},
          {"B1d", discrete.B1d},
          {"B2d", discrete.B2d}};
}

}  // namespace semiactive::model
