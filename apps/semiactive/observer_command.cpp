/// `semiactive observer design`: the offline design of the extended observer gain, written as JSON.
#include <complex>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/gain_file.hpp"
#include "semiactive/observer/observer_design.hpp"

namespace semiactive::apps {

namespace {

struct ObserverDesignOptions {
  std::string vehicle;
  std::string measurements = "slides";
  std::optional<double> lambda;
  double ts = model::kDefaultSamplingPeriod;
  observer::DesignSettings settings;
  std::string method = "lmi";
  bool no_fallback = false;
  bool robust = false;
  std::string out;
};

void run_design(const ObserverDesignOptions& options) {
  const model::VehicleParameters parameters = io::load_vehicle(options.vehicle);
  const model::FullCarModel car(parameters);
  const model::MeasurementSet set = model::parse_measurement_set(options.measurements);
  observer::DesignSettings settings = options.settings;
  settings.lambda = options.lambda.value_or(observer::default_lambda(set));
  settings.method = observer::parse_design_method(options.method);
  settings.fallback = !options.no_fallback;
  settings.robust_damping = options.robust;
  const model::DiscreteModel discrete = model::discretise(car, options.ts, set);

  const observer::AugmentedModel augmented = observer::augment(discrete, settings.lambda);
  const observer::DetectabilityReport report = observer::check_detectability(
      augmented, settings.mu, settings.radius, settings.state_scale, observer::noise_levels(settings));
  std::cout << "Observer design for '" << parameters.name << "', " << report.message << '\n';
  const observer::ObserverGain gain = observer::design_observer(car, discrete, settings);
  observer::save_gain(gain, options.out);

  double slowest = 0.0;
  for (const auto& z : gain.poles) slowest = std::max(slowest, std::abs(z));
  std::cout << std::setprecision(6) << "  method " << observer::to_string(gain.method) << ": "
            << gain.solver_status << "\n  disk mu " << gain.mu << ", radius " << gain.radius << " (reach "
            << gain.mu + gain.radius << "); noise " << gain.noise_accel << " m/s^2, " << gain.noise_position
            << " m; Ts " << gain.ts << " s"
            << "\n  poles: max |z| " << gain.pole_radius << ", max |z - mu| " << gain.disk_distance
            << " (slowest time constant " << -gain.ts / std::log(slowest) * 1e3 << " ms)"
            << "\n  H2 (unit sensor noise -> scaled error): bound gamma " << gain.gamma << ", Lyapunov "
            << gain.h2_norm << "\n  damping vertices c in {" << parameters.damper.c_min << ", "
            << parameters.damper.c_max << "}^4 ("
            << (gain.robust_damping ? "robust design" : "nominal design")
            << "): worst spectral radius of A(c) - L C(c) " << gain.vertex_radius << ", max |z - mu| "
            << gain.vertex_disk_distance << "\n  gain written to " << options.out << '\n';
}

}  // namespace

void register_observer_command(CLI::App& app) {
  auto options = std::make_shared<ObserverDesignOptions>();
  options->vehicle = (io::data_directory() / "vehicles" / "sedan.toml").string();
  CLI::App* observer = app.add_subcommand("observer", "The extended (state + road) H2 observer");
  observer->require_subcommand(1);
  CLI::App* cmd = observer->add_subcommand(
      "design",
      "Design the observer gain offline (H2 with poles in a disk, LMI by CSDP or Riccati) and write it");
  cmd->add_option("--vehicle", options->vehicle, "Vehicle parameter file (TOML)")->capture_default_str();
  cmd->add_option("--measurements", options->measurements, "Measurement set: slides or production")
      ->capture_default_str()
      ->check(CLI::IsMember({"slides", "production"}));
  cmd->add_option("--lambda", options->lambda,
                  "Road model w[k+1] = lambda w[k], in (0, 1] (default 1 for slides, 0.98 for production)");
  cmd->add_option("--ts", options->ts, "Sampling period [s]")->capture_default_str();
  cmd->add_option("--mu", options->settings.mu, "Centre of the pole disk")->capture_default_str();
  cmd->add_option("--radius", options->settings.radius, "Radius of the pole disk")->capture_default_str();
  cmd->add_option("--noise-accel", options->settings.noise_accel, "Accelerometer noise sigma [m/s^2]")
      ->capture_default_str();
  cmd->add_option("--noise-position", options->settings.noise_position, "Position sensor noise sigma [m]")
      ->capture_default_str();
  cmd->add_option("--method", options->method, "Design method: lmi (CSDP) or riccati")
      ->capture_default_str()
      ->check(CLI::IsMember({"lmi", "riccati"}));
  cmd->add_option("--riccati-weight", options->settings.riccati_weight,
                  "riccati: process noise q I in scaled units (larger: faster, noisier)")
      ->capture_default_str();
  cmd->add_flag("--no-fallback", options->no_fallback,
                "Fail instead of falling back to Riccati when CSDP fails");
  cmd->add_flag("--robust", options->robust,
                "lmi: one Lyapunov matrix for the 16 damping vertices (about 20 s; needs a slower disk, e.g. "
                "--radius 0.64)");
  cmd->add_option("--out", options->out, "Gain file to write (JSON)")->required();
  cmd->callback([options] { run_design(*options); });
}

}  // namespace semiactive::apps
