#include "semiactive/study/study_config.hpp"

#include "semiactive/io/toml_table.hpp"

namespace semiactive::study {

namespace {
std::filesystem::path relative_to(const std::filesystem::path& study_file, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_relative() ? study_file.parent_path() / p : p;
}
}  // namespace

StudyConfig load_study_config(const std::filesystem::path& file) {
  const toml::table document = io::parse_toml_file(file);
  io::TomlTable root(document, file.string(), "");
  StudyConfig c;
  c.file = file;

  io::TomlTable study = root.table("study");
  c.name = study.string_or("name", c.name);
  c.description = study.string_or("description", "");
  c.controllers = study.strings("controllers");
  if (c.controllers.empty()) study.fail("controllers", "must list at least one controller");
  const std::string estimation = study.string_or("estimation", "auto");
  if (estimation == "auto") {
    c.estimation = EstimationChoice::automatic;
  } else if (estimation == "observer") {
    c.estimation = EstimationChoice::observer;
  } else if (estimation == "true-state") {
    c.estimation = EstimationChoice::true_state;
  } else {
    study.fail("estimation", "must be \"auto\", \"observer\" or \"true-state\", got \"" + estimation + "\"");
  }
  const double jobs = study.number_or("jobs", 2.0);
  if (jobs < 1.0 || jobs > 64.0 || jobs != static_cast<int>(jobs))
    study.fail("jobs", "must be an integer in [1, 64]");
  c.jobs = static_cast<int>(jobs);
  c.reference = study.string_or("reference", c.reference);
  c.time_series = study.strings_or("time_series", c.time_series);
  c.road_estimate_controller = study.string_or("road_estimate_controller", c.road_estimate_controller);
  c.time_series_scenario = study.string_or("time_series_scenario", "");
  c.psd_scenario = study.string_or("psd_scenario", "");
  for (const std::string& f : study.strings_or("fronts", {})) c.fronts.push_back(relative_to(file, f));
  study.finish();

  if (std::optional<io::TomlTable> t = root.optional_table("limit")) {
    StudyLimit l;
    const auto integer = [&](std::string_view key, int fallback, int lo, int hi) {
      const double v = t->number_or(key, fallback);
      if (!(v >= lo && v <= hi) || v != static_cast<int>(v))
        t->fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
      return static_cast<int>(v);
    };
    l.points = integer("points", l.points, 2, 50);
    l.max_iterations = integer("max_iterations", l.max_iterations, 1, 1000);
    l.starts = t->strings_or("starts", {});
    l.refined_starts = integer("refined_starts", l.refined_starts, 0, 100);
    l.comfort_weighting = t->string_or("comfort_weighting", l.comfort_weighting);
    if (l.comfort_weighting != "wk" && l.comfort_weighting != "flat")
      t->fail("comfort_weighting", "must be \"wk\" or \"flat\", got \"" + l.comfort_weighting + "\"");
    t->finish();
    c.limit = l;
  }

  if (!root.has("scenario")) root.fail("scenario", "missing [[scenario]] tables");
  for (io::TomlTable& t : root.tables("scenario")) {
    StudyScenario s;
    if (!t.has("file")) t.fail("file", "missing (the scenario TOML, relative to the study file)");
    s.file = relative_to(file, t.string("file"));
    if (t.has("duration")) {
      s.duration_s = t.number("duration");
      if (!(*s.duration_s > 0.0)) t.fail("duration", "must be > 0");
    }
    s.exclude = t.strings_or("exclude", {});
    s.exclude_reason = t.string_or("exclude_reason", "");
    s.handling = t.string_or("handling", s.handling);
    if (s.handling != "roll_rms" && s.handling != "tyre_load_rms_ratio" && s.handling != "pitch_rms")
      t.fail("handling", "must be \"roll_rms\", \"pitch_rms\" or \"tyre_load_rms_ratio\"");
    t.finish();
    c.scenarios.push_back(std::move(s));
  }
  root.finish();
  return c;
}

}  // namespace semiactive::study
