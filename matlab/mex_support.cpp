#include "mex_support.hpp"

#include <stdexcept>

#include "semiactive/io/json_matrix.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/io/vehicle_json.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"
#include "semiactive/model/model_matrices.hpp"
#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"
#include "semiactive/run/closed_loop_run.hpp"
#include "semiactive/sim/scenario.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::mex {

nlohmann::json vehicle(const std::string& vehicle_file) {
  return io::vehicle_to_json(io::load_vehicle(vehicle_file));
}

nlohmann::json model(const std::string& vehicle_file, double ts, const std::string& measurements) {
  const model::VehicleParameters parameters = io::load_vehicle(vehicle_file);
  const model::FullCarModel car(parameters);
  const model::MeasurementSet set = model::parse_measurement_set(measurements);
  const model::DiscreteModel discrete = model::discretise(car, ts, set);
  // The layout of `semiactive model --json` (apps/semiactive/model_command.cpp).
  nlohmann::json out;
  out["vehicle"] = parameters.name;
  out["parameters"] = io::vehicle_to_json(parameters);
  out["ts"] = ts;
  out["measurements"] = std::string(model::to_string(set));
  out["state_names"] = model::FullCarModel::state_names();
  out["road_names"] = model::FullCarModel::road_names();
  out["input_names"] = model::FullCarModel::input_names();
  out["output_names"] = discrete.measurements.names;
  for (const model::NamedMatrix& m : model::model_matrices(car, discrete))
    out[std::string(m.name)] = io::matrix_to_json(m.value);
  return out;
}

Run simulate(const std::string& scenario_file, const std::string& controller) {
  const sim::Scenario scenario = sim::load_scenario(scenario_file);
  const run::RunRecord record = run::run_scenario(scenario, controller);
  Run out;
  out.metrics = record.metrics.to_json();
  out.columns = record.log.control.columns();
  for (const std::string& c : out.columns) {
    out.control.push_back(record.log.control.column(c));
    out.plant.push_back(record.log.plant.column(c));
  }
  return out;
}

nlohmann::json solve_qp(const std::string& problem, const std::string& mode, double kappa, int iterations,
                        double tolerance) {
  using namespace semiactive::solver;
  using namespace semiactive::ocp_qp_io;
  if (mode != "realtime" && mode != "accurate")
    throw std::invalid_argument("mode: must be \"realtime\" or \"accurate\", got \"" + mode + "\"");
  const OcpQp qp = problem.find('{') != std::string::npos
                       ? ocp_qp_from_json(nlohmann::json::parse(problem), "problem")
                       : read_ocp_qp(problem);
  // The settings of `semiactive qp solve` (apps/semiactive/qp_command.cpp).
  FmpcSettings settings =
      mode == "accurate" ? FmpcSettings::accurate(tolerance) : FmpcSettings::real_time(kappa);
  settings.kappa = kappa;
  if (iterations > 0) settings.max_newton_steps = settings.max_iterations = iterations;
  FmpcSolver fmpc(qp.dims, settings);
  const FmpcInfo info = fmpc.solve(qp);
  nlohmann::json out = solution_to_json(qp, fmpc.solution(), info);
  out["mode"] = std::string(to_string(settings.mode));
  out["solve_time_us"] = info.solve_time_us;
  out["detail"] = std::string(info.detail);
  return out;
}

}  // namespace semiactive::mex
