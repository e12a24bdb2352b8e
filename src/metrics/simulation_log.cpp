#include "semiactive/metrics/simulation_log.hpp"

#include <charconv>
#include <fstream>
#include <stdexcept>

namespace semiactive::metrics {

SimulationLog::SimulationLog(std::vector<std::string> columns, std::size_t rows)
    : columns_(std::move(columns)) {
  if (columns_.empty()) throw std::invalid_argument("simulation log: no columns");
  values_.reserve(rows * columns_.size());
}

void SimulationLog::append(std::span<const double> values) {
  if (values.size() != columns_.size()) throw std::invalid_argument("simulation log: row of the wrong size");
  values_.insert(values_.end(), values.begin(), values.end());
}

std::size_t SimulationLog::index(std::string_view column) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == column) return i;
  }
  throw std::out_of_range("simulation log: no column '" + std::string(column) + "'");
}

bool SimulationLog::has(std::string_view column) const {
  for (const auto& c : columns_) {
    if (c == column) return true;
  }
  return false;
}

std::vector<double> SimulationLog::column(std::string_view name) const {
  const std::size_t j = index(name);
  std::vector<double> out(rows());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = at(i, j);
  return out;
}

void SimulationLog::write_csv(const std::filesystem::path& file) const {
  std::string text;
  text.reserve(values_.size() * 14 + 1024);
  for (std::size_t j = 0; j < columns_.size(); ++j) text += (j ? "," : "") + columns_[j];
  text += '\n';
  char buffer[32];
  for (std::size_t i = 0; i < rows(); ++i) {
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      if (j) text += ',';
      const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, at(i, j));
      text.append(buffer, ec == std::errc() ? end : buffer);
    }
    text += '\n';
  }
  files::write_file_atomically(file, text);
}

}  // namespace semiactive::metrics
