/// `semiactive observer design`: the offline design of the extended observer gain, written as JSON.
#include <complex>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "semiactive/files/output_file.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive::apps {

namespace {

/// The disk radius the robust and scheduled designs use when --radius is not given (reach 0.99 with mu
/// 0.35; docs/observer.md: both are infeasible in the default 0.6).
constexpr double kGuaranteedRadius = 0.64;

struct ObserverDesignOptions {
  std::string vehicle;
  std::string measurements = "slides";
  std::optional<double> lambda;
  double ts = model::kDefaultSamplingPeriod;
  observer::DesignSettings settings;
  std::string method = "lmi";
  bool no_fallback = false;
  bool robust = false;
  bool scheduled = false;
  std::string damping = "nominal";
  bool radius_given = false;  ///< --radius on the command line (else robust/scheduled use 0.64)
  std::string schedule = "affine";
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
  settings.damping = observer::parse_damping_design(options.robust      ? "robust"
                                                    : options.scheduled ? "scheduled"
                                                                        : options.damping);
  settings.schedule = observer::parse_schedule_kind(options.schedule);
  // The vertex LMIs of the guaranteed designs are infeasible in the default disk (0.35, 0.6).
  if (settings.damping != observer::DampingDesign::nominal && !options.radius_given) {
    settings.radius = kGuaranteedRadius;
    std::cout << "damping design " << observer::to_string(settings.damping) << ": disk radius "
              << kGuaranteedRadius << " (no --radius given; infeasible in the default "
              << options.settings.radius << ")\n";
  }
  const model::DiscreteModel discrete = model::discretise(car, options.ts, set);

  const observer::AugmentedModel augmented = observer::augment(discrete, settings.lambda);
  const observer::DetectabilityReport report = observer::check_detectability(
      augmented, settings.mu, settings.radius, settings.state_scale, observer::noise_levels(settings));
  std::cout << "Observer design for '" << parameters.name << "', " << report.message << '\n';
  const observer::ObserverGain gain = observer_design::design_observer(car, discrete, settings);
  // The program's one writer: a device, FIFO or folder is not replaced, a missing folder is not made.
  files::write_file_atomically(options.out, observer_design::gain_to_json(gain).dump(2) + "\n");

  double slowest = 0.0;
  for (const auto& z : gain.poles) slowest = std::max(slowest, std::abs(z));
  std::cout << std::setprecision(6) << "  method " << observer::to_string(gain.method) << ": "
            << gain.solver_status << "\n  disk mu " << gain.mu << ", radius " << gain.radius << " (reach "
            << gain.mu + gain.radius << "); noise " << gain.noise_accel << " m/s^2, " << gain.noise_position
            << " m; Ts " << gain.ts << " s" << std::setprecision(8) << "\n  poles at c_nom: max |z| "
            << gain.pole_radius << ", max |z - mu| " << gain.disk_distance
            << (gain.disk_distance < gain.radius ? " < " : " >= ") << gain.radius
            << " (slowest time constant " << std::setprecision(4) << -gain.ts / std::log(slowest) * 1e3
            << " ms)" << std::setprecision(6) << "\n  H2 (unit sensor noise -> scaled error"
            << (gain.filter_gains.empty() ? "" : ", filtered form") << "): bound gamma " << gain.gamma
            << ", Lyapunov " << gain.h2_norm << "\n  damping: " << observer::to_string(gain.damping)
            << " design";
  if (gain.damping == observer::DampingDesign::scheduled)
    std::cout << " (" << observer::to_string(gain.schedule) << ", " << gain.filter_gains.size() << " gains)";
  std::cout << "; error matrix (I - M(c) C(c)) A(c) at the 16 vertices c in {" << parameters.damper.c_min
            << ", " << parameters.damper.c_max << "}^4: worst spectral radius " << gain.vertex_radius
            << ", max |z - mu| " << gain.vertex_disk_distance
            << "\n  spectral radius per vertex (corner i at c_max "
            << "when bit i of the index is set):";
  for (std::size_t i = 0; i < gain.vertex_radii.size(); ++i)
    std::cout << (i % 8 == 0 ? "\n   " : "") << ' ' << i << ": " << std::setprecision(5)
              << gain.vertex_radii[i];
  std::cout << std::setprecision(6) << "\n  " << gain.interior_samples
            << " random interior points: worst spectral radius " << gain.sampled_radius << ", max |z - mu| "
            << gain.sampled_disk_distance << "\n  design time " << gain.design_seconds
            << " s\n  gain written to " << options.out << '\n';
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
  CLI::Option* radius = cmd->add_option("--radius", options->settings.radius,
                                        "Radius of the pole disk (robust/scheduled without it: 0.64)")
                            ->capture_default_str();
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
  cmd->add_option(
         "--damping", options->damping,
         "lmi: nominal (c_nom only; the default, best in the loop), robust (one gain for the 16 damping "
         "vertices) or scheduled (gain interpolated in the damping command, common P for the 16 vertices); "
         "robust and scheduled need the slower disk 0.35/0.64")
      ->capture_default_str()
      ->check(CLI::IsMember({"nominal", "robust", "scheduled"}));
  cmd->add_flag("--robust", options->robust, "Same as --damping robust (radius 0.64 unless --radius)");
  cmd->add_flag("--scheduled", options->scheduled,
                "Same as --damping scheduled (radius 0.64 unless --radius)");
  cmd->add_option(
         "--schedule", options->schedule,
         "scheduled: affine (M0 + sum_j theta_j M_j, 5 gains) or multilinear (16 vertex gains; larger SDP)")
      ->capture_default_str()
      ->check(CLI::IsMember({"affine", "multilinear"}));
  cmd->add_flag("--h2-at-vertices", options->settings.h2_at_vertices,
                "robust/scheduled: the H2 LMIs at every vertex instead of at c_nom only (larger SDP)");
  cmd->add_option("--samples", options->settings.interior_samples,
                  "Random interior points of the damping box checked after the design")
      ->capture_default_str();
  cmd->add_option("--out", options->out, "Gain file to write (JSON)")->required();
  cmd->callback([options, radius] {
    options->radius_given = radius->count() > 0;
    run_design(*options);
  });
}

}  // namespace semiactive::apps
