#include "semiactive/sweep/sweep_results.hpp"

#include <sstream>
#include <stdexcept>

namespace semiactive::sweep {

namespace {

/// RFC 4180 quoting; a newline becomes a space so that a row stays one line.
std::string csv_field(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (text.find_first_of(",\"") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string join(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) line += ',';
    line += csv_field(fields[i]);
  }
  line += '\n';
  return line;
}

}  // namespace

std::vector<std::string> result_columns(const std::vector<std::string>& varied_keys) {
  std::vector<std::string> c = {"run", "run_id", "scenario", "scenario_file", "controller"};
  c.insert(c.end(), varied_keys.begin(), varied_keys.end());
  for (const std::string& k : metric_keys()) c.push_back(k);
  c.push_back("wall_time_s");
  c.push_back("error");
  return c;
}

std::string result_row(const SweepRun& run, const SweepResult& result,
                       const std::vector<std::string>& varied_keys) {
  std::vector<std::string> f = {std::to_string(run.index), run.id, result.scenario_name, run.scenario_label,
                                run.controller};
  for (const std::string& key : varied_keys) {
    std::string value;
    for (const sim::ScenarioOverride& o : run.overrides) {
      if (o.key() == key) value = o.value_text();
    }
    f.push_back(value);
  }
  for (const std::string& k : metric_keys()) {
    // nlohmann's dump writes the shortest text that reads back as the same double.
    f.push_back(result.error.empty() && result.metrics.contains(k) ? result.metrics.at(k).dump() : "");
  }
  std::ostringstream wall;
  wall << result.wall_time_s;
  f.push_back(wall.str());
  f.push_back(result.error);
  return join(f);
}

std::set<std::string> completed_run_ids(const std::filesystem::path& csv,
                                        const std::vector<std::string>& columns) {
  std::set<std::string> ids;
  if (!std::filesystem::exists(csv) || std::filesystem::file_size(csv) == 0) return ids;
  std::string text;
  {
    std::ifstream in(csv, std::ios::binary);
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
  }
  const std::string::size_type complete = text.rfind('\n');
  if (complete == std::string::npos) {
    std::filesystem::resize_file(csv, 0);  // not even a whole header
    return ids;
  }
  if (complete + 1 != text.size()) {
    std::filesystem::resize_file(csv, complete + 1);
    text.resize(complete + 1);
  }
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  if (line + "\n" != join(columns)) {
    throw std::runtime_error(csv.string() +
                             ": its columns are not this sweep's (another sweep's results?); "
                             "use another --out folder, or delete the file");
  }
  while (std::getline(lines, line)) {
    // "run,run_id,...": neither field is ever quoted.
    const auto first = line.find(',');
    const auto second = first == std::string::npos ? first : line.find(',', first + 1);
    if (second != std::string::npos) ids.insert(line.substr(first + 1, second - first - 1));
  }
  return ids;
}

SweepResultsWriter::SweepResultsWriter(const std::filesystem::path& csv,
                                       const std::vector<std::string>& columns)
    : path_(csv) {
  const bool fresh = !std::filesystem::exists(csv) || std::filesystem::file_size(csv) == 0;
  out_.open(csv, std::ios::app | std::ios::binary);
  if (!out_) throw std::runtime_error(csv.string() + ": cannot open for writing");
  if (fresh) append(join(columns));
}

void SweepResultsWriter::append(const std::string& row) {
  out_ << row;
  out_.flush();
  if (!out_) throw std::runtime_error(path_.string() + ": write failed");
}

}  // namespace semiactive::sweep
