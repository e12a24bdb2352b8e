#pragma once
/// The runs of a sweep: every scenario x controller x point of the grid, each a self-contained
/// description (files, names, overrides) that an executor can run on this machine or send elsewhere.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "semiactive/sim/scenario_override.hpp"
#include "semiactive/sweep/sweep_spec.hpp"

namespace semiactive::sweep {

struct SweepRun {
  std::size_t index = 0;  ///< position in the sweep's expansion, from 0
  /// 16 hex digits, a hash of the scenario (as written), the controller and the overrides: the same run
  /// keeps its id when values are added to the sweep file, which is what --resume matches on.
  std::string id;
  std::string scenario_label;  ///< the scenario file as written in the sweep file
  std::filesystem::path scenario_file;
  std::string controller;
  std::vector<sim::ScenarioOverride> overrides;  ///< the grid's values for this run, in varied_keys() order
};

/// Every run of the sweep: for each scenario (in file order), each controller, the cartesian product of
/// the dimensions that apply to the controller (the last dimension varies fastest). A sweep without a
/// grid has one run per scenario and controller.
std::vector<SweepRun> expand_runs(const SweepSpec& spec);

}  // namespace semiactive::sweep
