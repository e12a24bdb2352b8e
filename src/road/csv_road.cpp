#include "semiactive/road/csv_road.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>

namespace semiactive::road {
namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t begin = 0;
  while (true) {
    const auto comma = line.find(',', begin);
    fields.push_back(
        trim(line.substr(begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return fields;
}

constexpr const char* kColumnNames[3] = {"distance_m", "left_m", "right_m"};

void check_columns(const std::vector<double>& distance, const std::vector<double>& left,
                   const std::vector<double>& right, const std::string& source) {
  if (distance.size() != left.size() || distance.size() != right.size())
    throw RoadFileError(source, 0, "columns distance_m, left_m, right_m must have the same size");
  if (distance.size() < 2) throw RoadFileError(source, 0, "needs at least two rows of data");
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (!std::isfinite(distance[i]) || !std::isfinite(left[i]) || !std::isfinite(right[i]))
      throw RoadFileError(source, 0, "row " + std::to_string(i) + " is not finite");
    if (i > 0 && !(distance[i] > distance[i - 1]))
      throw RoadFileError(source, 0,
                          "distance_m must be strictly increasing (row " + std::to_string(i) + ")");
  }
}

std::string location_message(const std::string& file, std::size_t line, const std::string& reason) {
  std::string message = file;
  if (line > 0) {
    message += ':';
    message += std::to_string(line);
  }
  message += ": ";
  message += reason;
  return message;
}

}  // namespace

RoadFileError::RoadFileError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(location_message(file, line, reason)), file_(std::move(file)), line_(line) {}

CsvRoad::CsvRoad(std::vector<double> distance_m, std::vector<double> left_m, std::vector<double> right_m)
    : distance_(std::move(distance_m)), left_(std::move(left_m)), right_(std::move(right_m)) {
  check_columns(distance_, left_, right_, "<memory>");
}

CsvRoad CsvRoad::from_file(const std::filesystem::path& path, double offset_m) {
  std::error_code error;
  if (std::filesystem::exists(path, error) && !std::filesystem::is_regular_file(path, error))
    throw RoadFileError(path.string(), 0, "not a regular file (a directory or a device)");
  std::ifstream input(path);
  if (!input) throw RoadFileError(path.string(), 0, "cannot open the file");
  return parse(input, path.string(), offset_m);
}

CsvRoad CsvRoad::parse(std::istream& input, const std::string& source_name, double offset_m) {
  if (!std::isfinite(offset_m)) throw RoadFileError(source_name, 0, "start offset must be finite");
  std::vector<double> distance, left, right;
  std::string line;
  std::size_t line_number = 0;
  bool header_seen = false;
  std::size_t last_data_line = 0;
  while (std::getline(input, line)) {
    ++line_number;
    const auto content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const auto fields = split(content);
    if (fields.size() != 3)
      throw RoadFileError(source_name, line_number,
                          "expected 3 comma-separated columns (distance_m,left_m,right_m), got " +
                              std::to_string(fields.size()));
    if (!header_seen) {
      for (int c = 0; c < 3; ++c)
        if (fields[c] != kColumnNames[c])
          throw RoadFileError(source_name, line_number,
                              "header must be 'distance_m,left_m,right_m' (column " + std::to_string(c + 1) +
                                  " is '" + std::string(fields[c]) + "')");
      header_seen = true;
      continue;
    }
    double values[3];
    for (int c = 0; c < 3; ++c) {
      const auto field = fields[c];
      const char* begin = field.data();
      const char* end = field.data() + field.size();
      if (!field.empty() && *begin == '+') ++begin;
      const auto [ptr, ec] = std::from_chars(begin, end, values[c]);
      if (field.empty() || ec != std::errc() || ptr != end)
        throw RoadFileError(source_name, line_number,
                            std::string(kColumnNames[c]) + " is not a number ('" + std::string(field) + "')");
      if (!std::isfinite(values[c]))
        throw RoadFileError(source_name, line_number,
                            std::string(kColumnNames[c]) + " is not finite ('" + std::string(field) + "')");
    }
    const double x = values[0] + offset_m;
    if (!distance.empty() && !(x > distance.back()))
      throw RoadFileError(source_name, line_number,
                          "distance_m must be strictly increasing (" + std::string(fields[0]) +
                              " after line " + std::to_string(last_data_line) + ")");
    distance.push_back(x);
    left.push_back(values[1]);
    right.push_back(values[2]);
    last_data_line = line_number;
  }
  if (!header_seen) throw RoadFileError(source_name, 0, "empty file (no header 'distance_m,left_m,right_m')");
  if (distance.size() < 2)
    throw RoadFileError(source_name, line_number,
                        "needs at least two rows of data, got " + std::to_string(distance.size()));
  CsvRoad road;
  road.distance_ = std::move(distance);
  road.left_ = std::move(left);
  road.right_ = std::move(right);
  return road;
}

double CsvRoad::height(Track track, double distance_m) const {
  if (!(distance_m >= distance_.front() && distance_m <= distance_.back())) return 0.0;
  const auto& z = track == Track::left ? left_ : right_;
  // First row with distance > x, then interpolate between it and the row before.
  auto upper = std::upper_bound(distance_.begin(), distance_.end(), distance_m);
  if (upper == distance_.end()) return z.back();
  const auto i = static_cast<std::size_t>(upper - distance_.begin());
  const double w = (distance_m - distance_[i - 1]) / (distance_[i] - distance_[i - 1]);
  return z[i - 1] + w * (z[i] - z[i - 1]);
}

}  // namespace semiactive::road
