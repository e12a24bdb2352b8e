#include "semiactive/limit/limit_files.hpp"

#include <cmath>
#include <sstream>

#include "semiactive/metrics/simulation_log.hpp"

namespace semiactive::limit {

namespace {

double percent_change(double value, double reference) {
  return reference != 0.0 ? 100.0 * (value / reference - 1.0) : 0.0;
}

nlohmann::json point_json(const std::string& name, const metrics::ClosedLoopMetrics& m) {
  return {{"name", name},
          {"heave_acceleration_rms", m.heave_acceleration_rms},
          {"heave_acceleration_wk_rms", m.heave_acceleration_wk_rms},
          {"tyre_load_rms_ratio", m.tyre_load_rms_ratio}};
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

void write_command_file(const std::filesystem::path& file, const std::vector<model::CornerVector>& commands,
                        double ts) {
  std::ostringstream out;
  out.precision(17);
  out << "step,time";
  for (auto corner : model::kCornerNames) out << ",command_" << corner;
  out << '\n';
  for (std::size_t k = 0; k < commands.size(); ++k) {
    out << k << ',' << static_cast<double>(k) * ts;
    for (int c = 0; c < model::kCorners; ++c) out << ',' << commands[k](c);
    out << '\n';
  }
  files::write_file_atomically(file, out.str());
}

nlohmann::json limit_to_json(const ScenarioLimitProblem& problem, const ScenarioLimit& limit) {
  const sim::Scenario& s = problem.scenario();
  const metrics::ClosedLoopMetrics& passive = problem.law_metrics().front();
  nlohmann::json starts = nlohmann::json::array();
  for (const LimitStart& st : limit.starts) {
    nlohmann::json j{
        {"name", st.name}, {"cost", st.cost}, {"refined", st.refined}, {"refined_cost", st.refined_cost}};
    if (st.refined)
      j.update({{"iterations", st.info.iterations},
                {"accepted", st.info.accepted},
                {"qp_iterations", st.info.qp_iterations},
                {"qp_failures", st.info.qp_failures},
                {"stop", st.info.stop},
                {"seconds", st.info.seconds},
                {"seconds_linearise", st.info.seconds_linearise},
                {"seconds_lq", st.info.seconds_lq},
                {"seconds_simulate", st.info.seconds_simulate}});
    starts.push_back(j);
  }
  return {{"scenario", s.name},
          {"file", s.file.string()},
          {"duration", s.duration_s},
          {"periods", s.steps()},
          {"ts", s.ts},
          {"plant_step", s.plant.step},
          {"damper", s.damper == sim::DamperKind::ideal ? "ideal" : "er"},
          {"time_constant", s.vehicle.damper.time_constant},
          {"objective",
           {{"comfort_weighting", to_string(problem.comfort_weighting())},
            {"comfort_metric", comfort_metric(problem.comfort_weighting())},
            {"tyre_load_weight", limit.tyre_load_weight},
            {"cost", limit.cost},
            {"comfort_mean_square", limit.comfort_mean_square},
            {"tyre_mean_square", limit.tyre_mean_square}}},
          {"metrics", limit.metrics.to_json()},
          {"passive", passive.to_json()},
          {"change_against_passive_percent",
           {{"heave_acceleration_rms",
             percent_change(limit.metrics.heave_acceleration_rms, passive.heave_acceleration_rms)},
            {"heave_acceleration_wk_rms",
             percent_change(limit.metrics.heave_acceleration_wk_rms, passive.heave_acceleration_wk_rms)},
            {"tyre_load_rms_ratio",
             percent_change(limit.metrics.tyre_load_rms_ratio, passive.tyre_load_rms_ratio)}}},
          {"best_start", limit.best_start},
          {"starts", starts},
          {"seconds", limit.seconds}};
}

nlohmann::json front_to_json(const ScenarioLimitProblem& problem, const std::vector<ScenarioLimit>& front) {
  nlohmann::json points = nlohmann::json::array(), laws = nlohmann::json::array();
  double seconds = 0.0;
  for (const ScenarioLimit& l : front) {
    nlohmann::json p = point_json("limit", l.metrics);
    p.update({{"tyre_load_weight", l.tyre_load_weight},
              {"cost", l.cost},
              {"best_start", l.best_start},
              {"seconds", l.seconds}});
    points.push_back(p);
    seconds += l.seconds;
  }
  for (std::size_t i = 0; i < problem.law_names().size(); ++i)
    laws.push_back(point_json(problem.law_names()[i], problem.law_metrics()[i]));
  const metrics::ClosedLoopMetrics& passive = problem.law_metrics().front();
  const ComfortWeighting w = problem.comfort_weighting();
  const double at_passive = comfort_at_road_holding(front, w, passive.tyre_load_rms_ratio);
  const std::string metric(comfort_metric(w));
  return {{"scenario", problem.scenario().name},
          {"points", points},
          {"laws", laws},
          {"at_passive_road_holding",
           {{"tyre_load_rms_ratio", passive.tyre_load_rms_ratio},
            {"comfort_metric", metric},
            {metric, number_or_null(at_passive)},
            {"change_percent", number_or_null(percent_change(at_passive, comfort_of(passive, w)))}}},
          {"seconds", seconds}};
}

LimitFiles save_limit(const std::filesystem::path& folder, const ScenarioLimitProblem& problem,
                      const ScenarioLimit& limit, const std::vector<ScenarioLimit>& front) {
  LimitFiles files;
  files.commands = folder / "limit-commands.csv";
  files.json = folder / "limit.json";
  write_command_file(files.commands, limit.commands, problem.scenario().ts);
  nlohmann::json j = limit_to_json(problem, limit);
  j["commands_file"] = files.commands.filename().string();
  files::write_file_atomically(files.json, j.dump(2));
  if (!front.empty()) {
    files.front_csv = folder / "front.csv";
    files.front_json = folder / "front.json";
    std::ostringstream csv;
    csv.precision(10);
    csv << "tyre_load_weight,heave_acceleration_rms,heave_acceleration_wk_rms,tyre_load_rms_ratio,cost,"
           "seconds\n";
    for (const ScenarioLimit& l : front)
      csv << l.tyre_load_weight << ',' << l.metrics.heave_acceleration_rms << ','
          << l.metrics.heave_acceleration_wk_rms << ',' << l.metrics.tyre_load_rms_ratio << ',' << l.cost
          << ',' << l.seconds << '\n';
    files::write_file_atomically(files.front_csv, csv.str());
    files::write_file_atomically(files.front_json, front_to_json(problem, front).dump(2));
  }
  return files;
}

}  // namespace semiactive::limit
