#pragma once
// The sedan, its discrete model at 5 ms and realistic states for the control tests.
#include <toml++/toml.h>

#include <string>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"

namespace semiactive::testing {

struct SedanFixture {
  model::FullCarModel car{io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml")};
  model::DiscreteModel discrete = model::discretise(car, model::kDefaultSamplingPeriod);
  realtime_catalogue::ControllerContext context{&car, &discrete};

  /// State of the passive car `steps` samples after the left wheels hit a `height` step (roll, heave and
  /// wheel motion, every deflection rate non-zero).
  model::StateVector passive_state_after_step(int steps, double height = 0.02) const {
    model::StateVector x = model::StateVector::Zero();
    const model::CornerVector w(height, 0.3 * height, height, 0.3 * height);
    for (int k = 0; k < steps; ++k) x = discrete.Ad * x + discrete.B1d * w;
    return x;
  }
  /// The same state as seen relative to its road (road estimate handed to the controller).
  model::CornerVector step_road(double height = 0.02) const {
    return model::CornerVector(height, 0.3 * height, height, 0.3 * height);
  }
};

/// A TOML table parsed from text, kept alive with its view.
struct ParsedSettings {
  toml::table root;
  io::TomlTable table;
  explicit ParsedSettings(const std::string& text)
      : root(toml::parse(text)), table(root, "settings.toml", "controller") {}
};

}  // namespace semiactive::testing
