/// `semiactive road`: an OpenCRG road surface seen by the car (--crg FILE: its extent, its reference line and
/// where the four wheels run; --plot PNG draws the surface and the wheels' tracks with python/crg_plot.py),
/// and the road of a scenario written as an OpenCRG file (--scenario FILE --write-crg OUT).
#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "child_process.hpp"
#include "commands.hpp"
#include "python_support.hpp"
#include "semiactive/files/output_file.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/road/crg_reader.hpp"
#include "semiactive/road/crg_road.hpp"
#include "semiactive/road/crg_writer.hpp"
#include "semiactive/road/road_segment.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive::apps {

namespace {

struct RoadCommandOptions {
  std::string crg;
  std::string vehicle;
  double start = std::nan("");
  double lateral_offset = 0.0;
  std::string plot;
  std::string scenario;
  std::string write_crg;
  std::string format = "ldfi";
  double spacing = 0.05;
};

road::CrgFormat format_from(const std::string& name) {
  if (name == "lrfi") return road::CrgFormat::lrfi;
  if (name == "ldfi") return road::CrgFormat::ldfi;
  if (name == "krbi") return road::CrgFormat::krbi;
  if (name == "kdbi") return road::CrgFormat::kdbi;
  throw std::invalid_argument("road: --format must be lrfi, ldfi, krbi or kdbi, got " + name);
}

/// The surface and the wheels' tracks as the plot script reads them: at most ~1500 cross sections.
nlohmann::json plot_data(const road::CrgRoad& road, const model::VehicleParameters& car,
                         const std::string& file) {
  const road::CrgSurface& s = road.surface();
  const road::CrgData& d = s.data();
  const std::size_t nu = d.rows(), step = std::max<std::size_t>(1, nu / 1500);
  std::vector<double> u, v = d.v;
  for (std::size_t i = 0; i < nu; i += step) u.push_back(d.u_start + d.u_increment * static_cast<double>(i));
  nlohmann::json z = nlohmann::json::array();
  for (const double ui : u) {
    nlohmann::json row = nlohmann::json::array();
    for (const double vj : v) row.push_back(s.height(ui, vj));
    z.push_back(row);
  }
  const double v0 = road.placement().lateral_offset_m;
  const std::vector<std::pair<std::string, double>> wheels = {
      {"fl", v0 + car.tf}, {"fr", v0 - car.tf}, {"rl", v0 + car.tr}, {"rr", v0 - car.tr}};
  nlohmann::json tracks = nlohmann::json::object();
  for (const auto& [name, vw] : wheels) {
    nlohmann::json heights = nlohmann::json::array();
    for (const double ui : u) heights.push_back(s.height(ui, vw));
    tracks[name] = {{"v", vw}, {"z", heights}};
  }
  return {{"file", file},
          {"u", u},
          {"v", v},
          {"z", z},
          {"tracks", tracks},
          {"start_u", road.placement().start_u_m},
          {"wheelbase", car.wheelbase()}};
}

void describe_crg(const RoadCommandOptions& o) {
  const auto surface = std::make_shared<const road::CrgSurface>(road::read_crg_file(o.crg));
  const model::VehicleParameters car = io::load_vehicle(o.vehicle);
  const double start =
      std::isnan(o.start) ? std::min(surface->u_start() + car.wheelbase(), surface->u_end()) : o.start;
  const road::CrgRoad road(surface, road::CrgPlacement{start, 0.0, o.lateral_offset, road::CrgPastEnd::hold});
  const road::CrgData& d = surface->data();
  const auto& phi = surface->section_heading();
  std::cout << std::setprecision(6) << o.crg << '\n'
            << "  reference line: u from " << surface->u_start() << " to " << surface->u_end() << " m, "
            << d.rows() << " cross sections every " << d.u_increment << " m, heading change "
            << phi.back() - phi.front() << " rad\n"
            << "  long sections: " << d.v.size() << " from v = " << surface->v_right() << " to "
            << surface->v_left() << " m\n"
            << "  channels: " << (d.heading.empty() ? "" : "heading ") << (d.slope.empty() ? "" : "slope ")
            << (d.banking.empty() ? "" : "banking ") << "heights\n";
  std::cout << "  wheels (" << o.vehicle << ", lateral offset " << o.lateral_offset << " m): ";
  for (const auto& [name, lateral] : std::vector<std::pair<const char*, double>>{
           {"fl", car.tf}, {"fr", -car.tf}, {"rl", car.tr}, {"rr", -car.tr}}) {
    std::cout << name << " v = " << o.lateral_offset + lateral << " m";
    try {
      road.check_lateral(lateral);
    } catch (const std::exception&) {
      std::cout << " (beyond the border)";
    }
    std::cout << (name[1] == 'r' && name[0] == 'r' ? "\n" : ", ");
  }
  if (o.plot.empty()) return;
  std::string tried;
  const auto python = find_python(tried);
  if (!python)
    throw std::runtime_error("road: --plot needs python3 with numpy and matplotlib, and none was found:" +
                             tried + "\nOn Debian: apt-get install python3-numpy python3-matplotlib");
  const std::filesystem::path script = python_script("crg_plot.py");
  if (!std::filesystem::exists(script))
    throw std::runtime_error("road: script not found: " + script.string());
  const std::filesystem::path data = std::filesystem::path(o.plot).replace_extension(".json");
  files::write_file_atomically(data, plot_data(road, car, o.crg).dump());
  const ChildResult run = run_child({*python, script.string(), data.string(), o.plot});
  std::filesystem::remove(data);
  if (!run.succeeded())
    throw std::runtime_error("road: the plot script " + script.string() + " " + run.describe());
  std::cout << "wrote " << o.plot << '\n';
}

void write_scenario_road(const RoadCommandOptions& o) {
  const sim::Scenario scenario = sim::load_scenario(o.scenario);
  const road::RoadProfilePtr profile = road::make_road_profile(scenario.road);
  road::CrgSampling sampling;
  sampling.start_m = scenario.start_distance_m - scenario.vehicle.wheelbase();
  sampling.end_m = scenario.start_distance_m + scenario.speed_mps * scenario.duration_s;
  sampling.spacing_m = o.spacing;
  sampling.half_track_m = scenario.vehicle.tf;
  sampling.half_width_m = scenario.vehicle.tf + 0.75;
  road::CrgData d = road::crg_from_profile(*profile, sampling);
  std::ostringstream comment;
  comment << "The road of scenario " << scenario.name << " (" << o.scenario
          << ")\nwritten by semiactive road --write-crg: the tracks at v = +-" << scenario.vehicle.tf << " m";
  d.comment = comment.str();
  road::write_crg_file(d, format_from(o.format), o.write_crg);
  std::cout << "wrote " << o.write_crg << ": " << d.rows() << " cross sections, u from " << d.u_start
            << " to " << d.u_end() << " m\n";
}

}  // namespace

void register_road_command(CLI::App& app) {
  auto options = std::make_shared<RoadCommandOptions>();
  options->vehicle = (io::data_directory() / "vehicles" / "sedan.toml").string();
  CLI::App* road =
      app.add_subcommand("road", "Show an OpenCRG road surface, or write a scenario's road as one");
  road->add_option("--crg", options->crg, "OpenCRG file (.crg) to describe")->check(CLI::ExistingFile);
  road->add_option("--vehicle", options->vehicle, "vehicle file placing the wheels (--crg)")
      ->capture_default_str();
  road->add_option("--start", options->start,
                   "u where the front axle starts [m] (default: first u + wheelbase)");
  road->add_option("--lateral-offset", options->lateral_offset, "v of the car's centre line [m]")
      ->capture_default_str();
  road->add_option("--plot", options->plot, "PNG of the surface and the four wheels' tracks (--crg)");
  road->add_option("--scenario", options->scenario, "scenario whose road --write-crg writes")
      ->check(CLI::ExistingFile);
  road->add_option("--write-crg", options->write_crg, "OpenCRG file to write the scenario's road into");
  road->add_option("--format", options->format, "lrfi, ldfi, krbi or kdbi (--write-crg)")
      ->capture_default_str();
  road->add_option("--spacing", options->spacing, "REFERENCE_LINE_INCREMENT [m] (--write-crg)")
      ->capture_default_str();
  road->callback([options] {
    if (!options->crg.empty() == !options->scenario.empty())
      throw std::invalid_argument("road: give --crg FILE, or --scenario FILE with --write-crg OUT");
    if (!options->scenario.empty()) {
      if (options->write_crg.empty()) throw std::invalid_argument("road: --scenario needs --write-crg OUT");
      write_scenario_road(*options);
    } else {
      describe_crg(*options);
    }
  });
}

}  // namespace semiactive::apps
