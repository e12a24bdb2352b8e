#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"

namespace semiactive {
namespace {

Eigen::MatrixXd matrix(const nlohmann::json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j].get<double>();
  return m;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1e-300, b.cwiseAbs().maxCoeff());
}

TEST(ModelCommand, JsonHoldsParametersNamesAndMatrices) {
  const auto result =
      testing::run_cli("model --vehicle data/vehicles/sedan.toml --json --measurements production");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json j = nlohmann::json::parse(result.output);
  // The parameters in the vehicle file's layout (io::vehicle_to_json).
  for (const char* table : {"vehicle", "body", "front", "rear", "damper", "stops"}) {
    EXPECT_TRUE(j["parameters"].contains(table)) << table;
  }
  EXPECT_DOUBLE_EQ(j["parameters"]["body"]["pitch_inertia"].get<double>(), 2440.0);
  EXPECT_DOUBLE_EQ(j["ts"].get<double>(), 0.005);
  EXPECT_EQ(j["state_names"].size(), 14u);
  EXPECT_EQ(j["road_names"].size(), 4u);
  EXPECT_EQ(j["input_names"].size(), 4u);
  EXPECT_EQ(j["output_names"][4], "deflection_fl");

  const model::FullCarModel car(io::load_vehicle("data/vehicles/sedan.toml"));
  const model::DiscreteModel d = model::discretise(car, 0.005, model::MeasurementSet::production);
  EXPECT_LT(relative_error(matrix(j["A"]), car.A()), 1e-12);
  EXPECT_LT(relative_error(matrix(j["B1"]), car.B1()), 1e-12);
  EXPECT_LT(relative_error(matrix(j["B2"]), car.B2()), 1e-12);
  EXPECT_LT(relative_error(matrix(j["C"]), d.measurements.C), 1e-12);
  EXPECT_LT(relative_error(matrix(j["D1"]), d.measurements.D1), 1e-12);
  EXPECT_LT(relative_error(matrix(j["D2"]), d.measurements.D2), 1e-12);
  EXPECT_LT(relative_error(matrix(j["Ad"]), d.Ad), 1e-12);
  EXPECT_LT(relative_error(matrix(j["B1d"]), d.B1d), 1e-12);
  EXPECT_LT(relative_error(matrix(j["B2d"]), d.B2d), 1e-12);
}

TEST(ModelCommand, SummaryNamesThePassiveModes) {
  const auto result = testing::run_cli("model --vehicle data/vehicles/sedan.toml");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* mode : {"heave", "roll", "pitch", "wheel hop (front, bounce)"}) {
    EXPECT_NE(result.output.find(mode), std::string::npos) << mode;
  }
}

TEST(ModelCommand, BadVehicleFileIsAClearError) {
  const auto result = testing::run_cli("model --vehicle data/vehicles/missing.toml");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("data/vehicles/missing.toml: file not found"), std::string::npos)
      << result.output;
}

}  // namespace
}  // namespace semiactive
