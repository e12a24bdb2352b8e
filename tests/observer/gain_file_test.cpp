#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "../support/fresh_folder.hpp"
#include "../support/write_failure.hpp"
#include "observer_fixtures.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer_design/gain_file.hpp"

namespace semiactive {
namespace {

const observer::ObserverGain& gain() {
  return testing::sedan_gain(model::MeasurementSet::production, observer::DesignMethod::riccati);
}

std::string error_of(const nlohmann::json& j) {
  try {
    (void)observer_design::gain_from_json(j, "bad.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(GainFile, RoundTripKeepsTheGainAndItsFigures) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "semiactive_gain_roundtrip.json";
  observer_design::save_gain(gain(), file);
  const observer::ObserverGain back = observer_design::load_gain(file);
  EXPECT_EQ((back.L - gain().L).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(back.set, model::MeasurementSet::production);
  EXPECT_EQ(back.method, observer::DesignMethod::riccati);
  EXPECT_DOUBLE_EQ(back.lambda, gain().lambda);
  EXPECT_DOUBLE_EQ(back.gamma, gain().gamma);
  EXPECT_DOUBLE_EQ(back.pole_radius, gain().pole_radius);
  EXPECT_EQ(back.poles.size(), 18u);
  EXPECT_EQ(back.vehicle, "sedan");
  std::filesystem::remove(file);
}

TEST(GainFile, AFailedSaveLeavesTheOldFileWhole) {
  const std::filesystem::path file = testing::fresh_folder("gain_file") / "gain.json";
  observer_design::save_gain(gain(), file);
  std::ifstream before(file);
  const std::string old((std::istreambuf_iterator<char>(before)), std::istreambuf_iterator<char>());
  observer::ObserverGain other = gain();
  other.L *= 2.0;
  {
    const testing::FileSizeLimit limit(256);  // the file is several kB: the save fails part way
    EXPECT_THROW(observer_design::save_gain(other, file), std::runtime_error);
  }
  EXPECT_EQ((observer_design::load_gain(file).L - gain().L).cwiseAbs().maxCoeff(), 0.0);
  std::ifstream after(file);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(after)), std::istreambuf_iterator<char>()), old);
}

TEST(GainFile, EachKindOfBadFileIsRejectedNamingTheField) {
  const nlohmann::json good = observer_design::gain_to_json(gain());
  ASSERT_EQ(error_of(good), "");

  nlohmann::json j = good;
  j.erase("lambda");
  EXPECT_EQ(error_of(j), "bad.json: lambda: missing");

  j = good;
  j["L"].erase(j["L"].end() - 1);
  EXPECT_EQ(error_of(j), "bad.json: L: must have 18 rows, got 17");

  j = good;
  j["L"][4].erase(j["L"][4].begin());
  EXPECT_EQ(error_of(j), "bad.json: L[4]: must be a list of 8 numbers");

  j = good;
  j["L"][2][5] = std::numeric_limits<double>::quiet_NaN();  // written as null by JSON
  EXPECT_NE(error_of(j).find("bad.json: L[2][5]: not finite"), std::string::npos) << error_of(j);

  j = good;
  j["ts"] = "fast";
  EXPECT_EQ(error_of(j), "bad.json: ts: must be a number, got string");

  j = good;
  j["measurements"] = "lidar";
  EXPECT_EQ(error_of(j), "bad.json: measurements: must be 'slides' or 'production'");

  j = good;
  j["lambda"] = 1.5;
  EXPECT_EQ(error_of(j), "bad.json: lambda: must be in (0, 1]");

  j = good;
  j["format"] = "other/2";
  EXPECT_NE(error_of(j).find("bad.json: format: expected"), std::string::npos);

  EXPECT_NE(error_of(nlohmann::json::array()).find("must be a JSON object"), std::string::npos);
}

/// A scheduled gain (5 affine filter gains) built from the Riccati gain, for the file format only.
observer::ObserverGain scheduled_for_format() {
  observer::ObserverGain g = gain();
  g.damping = observer::DampingDesign::scheduled;
  g.schedule = observer::ScheduleKind::affine;
  g.box = observer::damping_box(testing::sedan());
  for (int k = 0; k < 5; ++k) g.filter_gains.push_back((1.0 + 0.1 * k) * g.L);
  g.vertex_radii.assign(16, 0.9);
  g.sampled_radius = 0.91;
  g.sampled_disk_distance = 0.55;
  g.interior_samples = 200;
  return g;
}

TEST(GainFile, ScheduledGainRoundTripsWithItsFilterGainsAndFigures) {
  const observer::ObserverGain g = scheduled_for_format();
  const observer::ObserverGain back =
      observer_design::gain_from_json(observer_design::gain_to_json(g), "x.json");
  EXPECT_EQ(back.damping, observer::DampingDesign::scheduled);
  EXPECT_EQ(back.schedule, observer::ScheduleKind::affine);
  ASSERT_EQ(back.filter_gains.size(), 5u);
  for (int k = 0; k < 5; ++k)
    EXPECT_EQ((back.filter_gains[k] - g.filter_gains[k]).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(back.box.c_nom, g.box.c_nom);
  EXPECT_DOUBLE_EQ(back.box.c_max, g.box.c_max);
  EXPECT_EQ(back.vertex_radii.size(), 16u);
  EXPECT_DOUBLE_EQ(back.sampled_radius, 0.91);
  EXPECT_EQ(back.interior_samples, 200);
}

TEST(GainFile, FormatOneFilesStillLoadAsNominalGains) {
  nlohmann::json j = observer_design::gain_to_json(gain());
  j["format"] = "semiactive-observer-gain/1";
  j.erase("damping_design");
  j.erase("vertex_radii");
  j.erase("design_seconds");
  const observer::ObserverGain back = observer_design::gain_from_json(j, "old.json");
  EXPECT_EQ(back.damping, observer::DampingDesign::nominal);
  EXPECT_TRUE(back.filter_gains.empty());
}

TEST(GainFile, BadScheduledFileIsRejectedNamingTheField) {
  const nlohmann::json good = observer_design::gain_to_json(scheduled_for_format());
  ASSERT_EQ(error_of(good), "");
  nlohmann::json j = good;
  j.erase("filter_gains");
  EXPECT_EQ(error_of(j), "bad.json: filter_gains: missing");
  j = good;
  j["filter_gains"].erase(j["filter_gains"].end() - 1);
  EXPECT_EQ(error_of(j),
            "bad.json: filter_gains: must be a list of 5 gain matrices for damping_design 'scheduled' with "
            "schedule 'affine', got 4");
  j = good;
  j["filter_gains"][3][7][2] = "x";
  EXPECT_EQ(error_of(j), "bad.json: filter_gains[3][7][2]: must be a number, got string");
  j = good;
  j["schedule"] = "cubic";
  EXPECT_EQ(error_of(j), "bad.json: schedule: must be 'affine' or 'multilinear'");
  j = good;
  j["damping_design"] = "adaptive";
  EXPECT_EQ(error_of(j), "bad.json: damping_design: must be 'nominal', 'robust' or 'scheduled'");
  j = good;
  j["damping_box"].erase("c_max");
  EXPECT_EQ(error_of(j), "bad.json: damping_box: c_max: missing");
  j = good;
  j["damping_box"]["c_nom"].erase(j["damping_box"]["c_nom"].begin());
  EXPECT_EQ(error_of(j), "bad.json: damping_box: c_nom: must have 4 rows, got 3");
  // A damping box other than the car's is refused by the observer.
  observer::ObserverGain other = scheduled_for_format();
  other.box.c_max = 5000.0;
  EXPECT_THROW(observer::ExtendedObserver(testing::sedan(), other), std::invalid_argument);
}

// The shipped gains the simulator loads for scenarios with default [observer] settings are the default
// design: nominal LMI in the disk (0.35, 0.6), poles strictly inside it at c_nom, every damping vertex
// Schur stable (the vertex check recorded in the file and recomputed here from L alone).
TEST(GainFile, ShippedGainsAreTheDefaultNominalDesign) {
  const observer::DesignSettings defaults;
  struct Shipped {
    const char* file;
    model::MeasurementSet set;
    double lambda;
  };
  for (const Shipped& f :
       {Shipped{"sedan_slides_lambda1.json", model::MeasurementSet::slides, 1.0},
        Shipped{"sedan_production_lambda098.json", model::MeasurementSet::production, 0.98}}) {
    const observer::ObserverGain g = observer_design::load_gain(io::data_directory() / "observers" / f.file);
    EXPECT_EQ(g.damping, observer::DampingDesign::nominal) << f.file;
    EXPECT_EQ(g.damping, defaults.damping) << f.file;
    EXPECT_EQ(g.method, observer::DesignMethod::lmi) << f.file << ": " << g.solver_status;
    EXPECT_EQ(g.set, f.set) << f.file;
    EXPECT_DOUBLE_EQ(g.lambda, f.lambda) << f.file;
    EXPECT_DOUBLE_EQ(g.mu, defaults.mu) << f.file;
    EXPECT_DOUBLE_EQ(g.radius, defaults.radius) << f.file;
    EXPECT_DOUBLE_EQ(g.noise_accel, defaults.noise_accel) << f.file;
    EXPECT_DOUBLE_EQ(g.noise_position, defaults.noise_position) << f.file;
    EXPECT_TRUE(g.filter_gains.empty()) << f.file;
    const observer::ExtendedObserver obs(testing::sedan(), g);
    const observer::AugmentedModel& m = obs.model();
    double disk = 0.0;
    for (const std::complex<double>& z : (m.A - g.L * m.C).eigenvalues())
      disk = std::max(disk, std::abs(z - g.mu));
    EXPECT_LT(disk, g.radius) << f.file;
    EXPECT_NEAR(disk, g.disk_distance, 1e-9) << f.file;
    double worst = 0.0;
    for (const observer::DampingVertex& v : observer::damping_vertices(m, testing::sedan()))
      worst = std::max(
          worst, observer::filtered_error_matrix(v, obs.filter_gain()).eigenvalues().cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1.0) << f.file << ": a damping vertex is unstable";
    EXPECT_NEAR(worst, g.vertex_radius, 1e-9) << f.file;
  }
}

TEST(GainFile, MissingOrMalformedFileIsAClearError) {
  try {
    (void)observer_design::load_gain("data/observers/missing.json");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "data/observers/missing.json: file not found");
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "semiactive_gain_broken.json";
  std::ofstream(file) << "{ \"format\": ";
  try {
    (void)observer_design::load_gain(file);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace semiactive
