#pragma once
// The sedan, its discrete model at 5 ms and realistic states for the control tests.
#include <toml++/toml.h>

#include <cmath>
#include <functional>
#include <string>

#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/control/mpc_settings.hpp"
#include "semiactive/io/toml_table.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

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

/// The sedan's parameters, read once.
inline const model::VehicleParameters& sedan_parameters() {
  static const model::VehicleParameters p =
      io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml");
  return p;
}
/// A front road estimate with a bump under the left track at period 60, the rear wheels' estimate with an
/// offset, as a function of the period k [m]: for the road previews.
inline model::CornerVector bump_front_road(int k) {
  const double z = 0.03 * std::exp(-std::pow((k - 60) / 8.0, 2));
  return model::CornerVector(z, 0.2 * z, 0.001, 0.001);
}

/// The slides' cost on the sedan (horizon 10, one move per period), asked for by name.
inline control::MpcCostSettings slides_cost() {
  return control::tuning_preset("slides", sedan_parameters());
}
/// lpv-mpc on the slides' cost with the slides' damper (no valve lag): the law of the source study.
inline control::LpvMpcSettings slides_lpv_mpc() {
  control::LpvMpcSettings s = control::lpv_mpc_settings(sedan_parameters(), "slides");
  s.damper = control::DamperPrediction{};
  return s;
}

/// A TOML table parsed from text, kept alive with its view.
struct ParsedSettings {
  toml::table root;
  io::TomlTable table;
  explicit ParsedSettings(const std::string& text)
      : root(toml::parse(text)), table(root, "settings.toml", "controller") {}
};

/// Hessian and gradient at 0 of a quadratic function of n variables, from function values only
/// (exact for a quadratic up to rounding), steps of size h.
inline void identify_quadratic(const std::function<double(const Eigen::VectorXd&)>& f, int n, double h,
                               Eigen::MatrixXd& H, Eigen::VectorXd& g) {
  H.resize(n, n);
  g.resize(n);
  const double f0 = f(Eigen::VectorXd::Zero(n));
  Eigen::VectorXd fi(n);
  for (int i = 0; i < n; ++i) fi(i) = f(h * Eigen::VectorXd::Unit(n, i));
  for (int i = 0; i < n; ++i) {
    g(i) = (fi(i) - f(-h * Eigen::VectorXd::Unit(n, i))) / (2 * h);
    for (int j = 0; j < n; ++j)
      H(i, j) =
          (f(h * (Eigen::VectorXd::Unit(n, i) + Eigen::VectorXd::Unit(n, j))) - fi(i) - fi(j) + f0) / (h * h);
  }
}

/// Objective of the OcpQp at U with the states simulated through its own dynamics.
inline double qp_objective(const solver::OcpQp& qp, const Eigen::VectorXd& U) {
  solver::OcpQpSolution s(qp.dims);
  s.x[0] = qp.x0;
  for (int k = 0; k < qp.dims.N; ++k) {
    s.u[k] = U.segment(4 * k, 4);
    s.x[k + 1] = qp.A[k] * s.x[k] + qp.B[k] * s.u[k] + qp.b[k];
  }
  return solver::objective(qp, s);
}

}  // namespace semiactive::testing
