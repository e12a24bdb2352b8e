#pragma once
/// The `replay` law: plays a sequence of damping commands read from a CSV file, whatever the car does. Any
/// sequence (the clairvoyant limit's among them, `semiactive limit`) can so be driven in `simulate` and its
/// metrics read as every law's are.
///
/// File: a header line, then one row per command. The header names either a `step` column (the control
/// period k, from 0: the command holds over [k Ts, (k+1) Ts)) or a `time` column (seconds: the command holds
/// from that time to the next row's, the last row for one period), and the four columns `command_fl`,
/// `command_fr`, `command_rl`, `command_rr` [N s/m]; other columns are ignored (when both are present, `step`
/// is used). Rows are strictly increasing in step or time, the commands finite and inside [c_min, c_max].
/// Outside the file's span the law commands nominal damping and reports a fallback.
#include <filesystem>
#include <memory>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"

namespace semiactive::catalogue {

/// A command sequence: the time each command starts [s] and the commands (4 corners, N s/m).
struct CommandSequence {
  std::vector<double> start_times;            ///< strictly increasing [s]
  std::vector<model::CornerVector> commands;  ///< one per start time [N s/m]
  double last_hold_s = 0.0;                   ///< how long the last command holds [s]
};

/// Reads a command file (layout above) for a control period `ts` [s] and the bounds the commands must lie in.
/// Throws std::invalid_argument "file: line n: reason" (or "file: reason").
CommandSequence read_command_sequence(const std::filesystem::path& file, double ts,
                                      const model::DampingBounds& bounds);

class ReplayLaw final : public control::Controller {
 public:
  ReplayLaw(CommandSequence sequence, const model::DampingBounds& bounds);
  std::string_view name() const override { return "replay"; }
  control::DampingCommand compute(const control::ControllerInput& input) noexcept override;

 private:
  CommandSequence sequence_;
  model::DampingBounds bounds_;
};

/// The law of the catalogue: `file` (required; relative to the settings file's folder) from the
/// [controllers.replay] table.
std::unique_ptr<control::Controller> make_replay_law(const realtime_catalogue::ControllerContext& context,
                                                     io::TomlTable* settings);

}  // namespace semiactive::catalogue
