#include "semiactive/run/closed_loop_run.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/run/run_files.hpp"

namespace semiactive::run {
namespace {

/// The slides' scenario up to just after the frontal bump (under the front wheels at 1 s).
sim::Scenario short_bumps(sim::Estimation estimation) {
  sim::Scenario s = sim::load_scenario(io::data_directory() / "scenarios" / "slides-bumps.toml");
  s.duration_s = 1.4;
  s.estimation = estimation;
  return s;
}

std::size_t lines_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

nlohmann::json without_timing(nlohmann::json metrics) {
  for (auto it = metrics.begin(); it != metrics.end();) {
    it = it.key().rfind("controller_time", 0) == 0 ? metrics.erase(it) : std::next(it);
  }
  return metrics;
}

TEST(ClosedLoopRun, SavedFilesHoldWhatTheRunComputed) {
  const sim::Scenario scenario = short_bumps(sim::Estimation::true_state);
  const RunRecord record = run_scenario(scenario, "skyhook");
  const auto dir = std::filesystem::temp_directory_path() / "semiactive_run_files";
  std::filesystem::remove_all(dir);
  const RunFiles files = save_run(scenario, "skyhook", record, dir);
  std::ifstream in(files.json);
  const nlohmann::json saved = nlohmann::json::parse(in);
  // The JSON is the record's metrics written at full precision: read back, every number is the same.
  EXPECT_EQ(saved.at("metrics"), nlohmann::json::parse(record.metrics.to_json().dump()));
  EXPECT_EQ(saved.at("configuration").at("controller"), "skyhook");
  EXPECT_EQ(saved.at("configuration").at("scenario"), scenario.name);
  const metrics::SimulationLog& logged =
      scenario.log_rate == sim::LogRate::plant ? record.log.plant : record.log.control;
  EXPECT_EQ(lines_of(files.csv), logged.rows() + 1);  // a header and one line per row
}

TEST(ClosedLoopRun, OnlyALawTheCatalogueSerialisesHoldsTheProcessLock) {
  EXPECT_TRUE(lock_if_not_reentrant("optimal-mpc").owns_lock());
  EXPECT_FALSE(lock_if_not_reentrant("lpv-mpc").owns_lock());
  EXPECT_FALSE(lock_if_not_reentrant("skyhook").owns_lock());
  EXPECT_FALSE(lock_if_not_reentrant("no-such-law").owns_lock());
}

TEST(ClosedLoopRun, SameScenarioSameNumbers) {
  const sim::Scenario scenario = short_bumps(sim::Estimation::true_state);
  const RunRecord a = run_scenario(scenario, "lpv-mpc");
  const RunRecord b = run_scenario(scenario, "lpv-mpc");
  EXPECT_GT(a.metrics.heave_acceleration_rms, 0.1);  // the bump was driven over
  EXPECT_EQ(without_timing(a.metrics.to_json()), without_timing(b.metrics.to_json()));
}

TEST(ClosedLoopRun, RepeatedObserverRunsGiveTheSameNumbers) {
  sim::Scenario scenario = short_bumps(sim::Estimation::observer);
  scenario.observer = sim::ObserverKind::gain;  // the LMI design, made once per process
  const RunRecord first = run_scenario(scenario, "skyhook");
  const RunRecord second = run_scenario(scenario, "skyhook");  // the gain designed for the first
  EXPECT_EQ(without_timing(first.metrics.to_json()), without_timing(second.metrics.to_json()));
  EXPECT_GT(first.metrics.heave_acceleration_rms, 0.1);
}

}  // namespace
}  // namespace semiactive::run
