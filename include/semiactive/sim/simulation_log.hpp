#pragma once
/// The time series of one closed-loop run, one row per control step, named columns (SI units; the
/// controller time in microseconds). Written as CSV; read by the metrics.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace semiactive::sim {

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

  /// Writes CSV (header line then rows, full precision) atomically: to a temporary file renamed
  /// over the target, so a reader never sees a half-written log.
  void write_csv(const std::filesystem::path& file) const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> values_;  ///< row-major
};

/// Writes text to a file atomically (temporary file in the same folder, then rename); creates folders.
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

}  // namespace semiactive::sim
