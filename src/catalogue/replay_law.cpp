#include "semiactive/catalogue/replay_law.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace semiactive::catalogue {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
  }
  return cells;
}

std::string text_of(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

CommandSequence read_command_sequence(const std::filesystem::path& file, double ts,
                                      const model::DampingBounds& bounds) {
  const std::string name = file.string();
  if (!(std::isfinite(ts) && ts > 0.0))
    throw std::invalid_argument(name + ": the control period must be > 0 s");
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(name + ": cannot open the command file");
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument(name + ": empty (no header line)");
  const std::vector<std::string> header = split_csv(line);
  const auto column = [&](const std::string& key) -> long {
    const auto it = std::find(header.begin(), header.end(), key);
    return it == header.end() ? -1 : static_cast<long>(it - header.begin());
  };
  const long step_column = column("step"), time_column = column("time");
  if (step_column < 0 && time_column < 0)
    throw std::invalid_argument(name + ": line 1: the header names neither a 'step' nor a 'time' column");
  std::array<long, model::kCorners> corner{};
  for (int c = 0; c < model::kCorners; ++c) {
    const std::string key = "command_" + std::string(model::kCornerNames[c]);
    corner[static_cast<std::size_t>(c)] = column(key);
    if (corner[static_cast<std::size_t>(c)] < 0)
      throw std::invalid_argument(name + ": line 1: the header has no '" + key + "' column");
  }
  CommandSequence s;
  s.last_hold_s = ts;
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> cells = split_csv(line);
    const std::string where = name + ": line " + std::to_string(number) + ": ";
    const auto value = [&](long index, const std::string& key) {
      if (index >= static_cast<long>(cells.size()))
        throw std::invalid_argument(where + "no value in column '" + key + "'");
      const std::string& text = cells[static_cast<std::size_t>(index)];
      std::size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || text.empty() || !std::isfinite(v))
        throw std::invalid_argument(where + key + ": not a finite number: '" + text + "'");
      return v;
    };
    double start = 0.0;
    if (step_column >= 0) {
      const double k = value(step_column, "step");
      if (k < 0.0 || k != std::floor(k))
        throw std::invalid_argument(where + "step: must be a whole number >= 0");
      start = k * ts;
    } else {
      start = value(time_column, "time");
    }
    if (!s.start_times.empty() && !(start > s.start_times.back() + 1e-9 * ts))
      throw std::invalid_argument(where + (step_column >= 0 ? "step" : "time") +
                                  ": rows must be strictly increasing");
    model::CornerVector command;
    for (int c = 0; c < model::kCorners; ++c) {
      const std::string key = "command_" + std::string(model::kCornerNames[c]);
      command(c) = value(corner[static_cast<std::size_t>(c)], key);
      if (command(c) < bounds.c_min || command(c) > bounds.c_max)
        throw std::invalid_argument(where + key + ": " + text_of(command(c)) + " N s/m lies outside [" +
                                    text_of(bounds.c_min) + ", " + text_of(bounds.c_max) + "]");
    }
    s.start_times.push_back(start);
    s.commands.push_back(command);
  }
  if (s.commands.empty()) throw std::invalid_argument(name + ": no command rows after the header");
  return s;
}

ReplayLaw::ReplayLaw(CommandSequence sequence, const model::DampingBounds& bounds)
    : sequence_(std::move(sequence)), bounds_(bounds) {
  if (sequence_.commands.empty() || sequence_.commands.size() != sequence_.start_times.size())
    throw std::invalid_argument("replay: the sequence has no commands, or not one per start time");
}

control::DampingCommand ReplayLaw::compute(const control::ControllerInput& input) noexcept {
  control::DampingCommand out;
  // The row in force: the last one starting at or before t (a tolerance for the sum of periods in t).
  const double t = input.time + 1e-9 * sequence_.last_hold_s;
  const auto next = std::upper_bound(sequence_.start_times.begin(), sequence_.start_times.end(), t);
  const bool before = next == sequence_.start_times.begin();
  const std::size_t row = before ? 0 : static_cast<std::size_t>(next - sequence_.start_times.begin()) - 1;
  const bool after = !before && next == sequence_.start_times.end() &&
                     input.time >= sequence_.start_times.back() + sequence_.last_hold_s * (1.0 - 1e-9);
  if (before || after || !std::isfinite(input.time)) {
    out.damping = bounds_.nominal;
    out.fallback = true;
    return out;
  }
  out.damping = sequence_.commands[row];
  return out;
}

std::unique_ptr<control::Controller> make_replay_law(const realtime_catalogue::ControllerContext& context,
                                                     io::TomlTable* settings) {
  const char* missing = "controllers.replay.file: the replay law needs the CSV file of its commands";
  if (settings == nullptr) throw std::invalid_argument(missing);
  const std::string text = settings->string_or("file", "");
  if (text.empty()) settings->fail("file", "the replay law needs the CSV file of its commands");
  settings->finish();
  std::filesystem::path file = text;
  if (file.is_relative()) file = std::filesystem::path(settings->file()).parent_path() / file;
  const model::DampingBounds bounds = model::DampingBounds::of(context.car->parameters());
  try {
    return std::make_unique<ReplayLaw>(read_command_sequence(file, context.discrete->ts, bounds), bounds);
  } catch (const std::invalid_argument& e) {
    settings->fail("file", e.what());
  }
}

}  // namespace semiactive::catalogue
