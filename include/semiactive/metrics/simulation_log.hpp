#pragma once
/// The time series of one closed-loop run, named columns (SI units; the controller time in
/// microseconds), one row per control period or per plant step. Written as CSV; read by the metrics.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "semiactive/files/output_file.hpp"
#include "semiactive/model/corner.hpp"

namespace semiactive::metrics {

class SimulationLog {
 public:
  /// Column names fixed at construction; `rows` reserves memory for that many rows.
  explicit SimulationLog(std::vector<std::string> columns, std::size_t rows = 0);

  /// Appends one row; values.size() must equal the number of columns.
  void append(std::span<const double> values);
  std::size_t rows() const { return values_.size() / columns_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }
  /// Index of a column; throws std::out_of_range naming it when absent.
  std::size_t index(std::string_view column) const;
  bool has(std::string_view column) const;
  /// A copy of one column.
  std::vector<double> column(std::string_view column) const;
  double at(std::size_t row, std::size_t column) const { return values_[row * columns_.size() + column]; }
  /// Overwrites one value of a row already appended.
  void set(std::size_t row, std::size_t column, double value) {
    values_.at(row * columns_.size() + column) = value;
  }

  /// Writes CSV (header line then rows, full precision) atomically: to a temporary file renamed
  /// over the target, so a reader never sees a half-written log.
  void write_csv(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;  ///< row-major
};

/// The two logs of a closed-loop run (sim::run_closed_loop) (columns of log_columns(), SI units, controller
/// time in us).
///  - `control`: one row per control period k, at t_k, with the forces in effect before the command of
///    step k and that command;
///  - `plant`: one row per plant integration step, at the end of the step (t_k + h, ..., t_k + Ts), with
///    the estimate, command and controller figures of the period it belongs to; `commands_outside` is
///    on the period's first row only, so that its column sums to the same count in both logs;
///    `heave_acceleration` is the value at the step's end and `heave_acceleration_start` at its start, both
///    with the damping that acted over the step (the two sides of the jumps the metrics integrate over);
///    in a control row they are the values just before and just after the period's command.
/// `static_tyre_load` is the reference of the dynamic_tyre_load columns: the static load of each tyre of the
/// plant's car, which differs from the controller's model under a payload fault.
struct ClosedLoopLog {
  SimulationLog control;
  SimulationLog plant;
  double ts = 0.0;          ///< control period [s]
  double plant_step = 0.0;  ///< plant integration step [s]
  /// Static load of each tyre of the plant's car (fl, fr, rl, rr) [N]; zero in a log not written by a run.
  model::CornerValues static_tyre_load{};
};

}  // namespace semiactive::metrics
