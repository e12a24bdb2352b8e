#pragma once
/// Road profile read from a CSV file.
#include <cstddef>
#include <filesystem>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "semiactive/road/road_profile.hpp"

namespace semiactive::road {

/// Error in a road CSV file; what() reads "<file>:<line>: <reason>".
class RoadFileError : public std::runtime_error {
 public:
  RoadFileError(std::string file, std::size_t line, const std::string& reason);
  const std::string& file() const { return file_; }
  /// 1-based line number (0 when the error concerns the whole file, e.g. it cannot be opened).
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

/// Profile from tabulated heights, linear interpolation between rows (binary search, O(log rows)
/// per call, no allocation), zero outside
/// [first distance, last distance] (shifted by an offset).
///
/// File format: a header line `distance_m,left_m,right_m`, then one row per point with three
/// numeric fields [m, m, m]; distances strictly increasing; at least two rows. Blank lines and
/// lines starting with `#` are skipped. Commas separate fields; spaces around fields are allowed.
class CsvRoad final : public RoadProfile {
 public:
  /// Reads `path`. @param offset_m added to every distance of the file [m].
  /// @throws RoadFileError naming the file, the line and the reason.
  static CsvRoad from_file(const std::filesystem::path& path, double offset_m = 0.0);
  /// Parses CSV text from a stream; `source_name` is used in error messages.
  static CsvRoad parse(std::istream& input, const std::string& source_name, double offset_m = 0.0);

  /// From columns directly (same checks, source name "<memory>"). Sizes must match, >= 2.
  CsvRoad(std::vector<double> distance_m, std::vector<double> left_m, std::vector<double> right_m);

  double height(Track track, double distance_m) const override;
  double start_m() const override { return distance_.front(); }
  double end_m() const override { return distance_.back(); }

  std::size_t size() const { return distance_.size(); }

 private:
  CsvRoad() = default;
  std::vector<double> distance_;
  std::vector<double> left_;
  std::vector<double> right_;
};

}  // namespace semiactive::road
