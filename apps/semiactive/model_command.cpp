/// `semiactive model`: the linear full-car model of a vehicle file, as a readable summary or as JSON.
#include <iomanip>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "semiactive/io/json_matrix.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/io/vehicle_json.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/modal_analysis.hpp"
#include "semiactive/model/model_matrices.hpp"

namespace semiactive::apps {

namespace {

struct ModelOptions {
  std::string vehicle;
  double ts = model::kDefaultSamplingPeriod;
  std::string measurements = "slides";
  bool json = false;
};

void run_model(const ModelOptions& options) {
  const model::VehicleParameters parameters = io::load_vehicle(options.vehicle);
  const model::FullCarModel car(parameters);
  const model::MeasurementSet set = model::parse_measurement_set(options.measurements);
  const model::DiscreteModel discrete = model::discretise(car, options.ts, set);

  if (options.json) {
    nlohmann::json out;
    out["vehicle"] = parameters.name;
    out["parameters"] = io::vehicle_to_json(parameters);
    out["ts"] = options.ts;
    out["measurements"] = std::string(model::to_string(set));
    out["state_names"] = model::FullCarModel::state_names();
    out["road_names"] = model::FullCarModel::road_names();
    out["input_names"] = model::FullCarModel::input_names();
    out["output_names"] = discrete.measurements.names;
    for (const model::NamedMatrix& m : model::model_matrices(car, discrete))
      out[std::string(m.name)] = io::matrix_to_json(m.value);
    std::cout << std::setprecision(17) << out.dump(2) << '\n';
    return;
  }

  const auto& p = parameters;
  std::cout << "Vehicle '" << p.name << "' (" << options.vehicle << ")\n"
            << "  sprung mass " << p.sprung_mass << " kg, Ix " << p.roll_inertia << " kg m^2, Iy "
            << p.pitch_inertia << " kg m^2, lf " << p.lf << " m, lr " << p.lr << " m, tf " << p.tf
            << " m, tr " << p.tr << " m\n"
            << "  damping bounds [" << p.damper.c_min << ", " << p.damper.c_max << "] N s/m, nominal "
            << p.front.nominal_damping << " (front) / " << p.rear.nominal_damping << " (rear) N s/m\n"
            << "  discretised by zero-order hold at Ts = " << options.ts * 1e3
            << " ms, spectral radius of Ad " << std::fixed << std::setprecision(6)
            << discrete.Ad.eigenvalues().cwiseAbs().maxCoeff() << "\n"
            << "  measurements '" << model::to_string(set) << "':";
  for (const auto& n : discrete.measurements.names) std::cout << ' ' << n;
  std::cout << "\n\nPassive modes (nominal damping):\n"
            << "  mode                          f_n [Hz]   f_d [Hz]   damping ratio\n";
  for (const model::Mode& m : model::passive_modes(car)) {
    std::cout << "  " << std::left << std::setw(28) << m.name << std::right << std::setw(10)
              << std::setprecision(3) << m.frequency_hz << std::setw(11) << m.damped_frequency_hz
              << std::setw(16) << std::setprecision(3) << m.damping_ratio << '\n';
  }
}

}  // namespace

void register_model_command(CLI::App& app) {
  auto options = std::make_shared<ModelOptions>();
  options->vehicle = (io::data_directory() / "vehicles" / "sedan.toml").string();
  CLI::App* cmd =
      app.add_subcommand("model", "Print the linear full-car model of a vehicle (summary or JSON)");
  cmd->add_option("--vehicle", options->vehicle, "Vehicle parameter file (TOML)")->capture_default_str();
  cmd->add_option("--ts", options->ts, "Sampling period of the discrete model [s]")->capture_default_str();
  cmd->add_option("--measurements", options->measurements, "Measurement set: slides or production")
      ->capture_default_str()
      ->check(CLI::IsMember({"slides", "production"}));
  cmd->add_flag("--json", options->json, "Print one JSON object with the parameters and all matrices");
  cmd->callback([options] { run_model(*options); });
}

}  // namespace semiactive::apps
