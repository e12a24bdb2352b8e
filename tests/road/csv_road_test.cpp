// Road profiles read from CSV: interpolation and the error messages on bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "semiactive/road/csv_road.hpp"

using namespace semiactive::road;

namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("semiactive_road_test_" + name + ".csv");
  std::ofstream(path) << text;
  return path;
}

// Expects from_file to fail at `line` with a message holding the file name, the line and `reason`.
void expect_error(const std::string& name, const std::string& text, std::size_t line,
                  const std::string& reason) {
  const auto path = write_temp(name, text);
  try {
    CsvRoad::from_file(path);
    ADD_FAILURE() << name << ": no error";
  } catch (const RoadFileError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.line(), line) << message;
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(message.find(path.string() + ":" + std::to_string(line) + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(reason), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

}  // namespace

TEST(CsvRoad, InterpolatesLinearlyAndIsZeroOutside) {
  std::istringstream text("distance_m,left_m,right_m\n0,0,0\n1.0, 0.02, -0.01\n3.0,0.0,0.03\n");
  const auto road = CsvRoad::parse(text, "inline");
  EXPECT_EQ(road.size(), 3u);
  EXPECT_DOUBLE_EQ(road.height(Track::left, 0.5), 0.01);
  EXPECT_DOUBLE_EQ(road.height(Track::right, 2.0), 0.01);
  EXPECT_DOUBLE_EQ(road.height(Track::left, 1.0), 0.02);
  EXPECT_DOUBLE_EQ(road.height(Track::right, 3.0), 0.03);
  EXPECT_EQ(road.height(Track::left, -0.1), 0.0);
  EXPECT_EQ(road.height(Track::right, 3.1), 0.0);
}

TEST(CsvRoad, OffsetShiftsDistances) {
  std::istringstream text("distance_m,left_m,right_m\n0,0,0\n2,0.02,0\n");
  const auto road = CsvRoad::parse(text, "inline", 10.0);
  EXPECT_DOUBLE_EQ(road.start_m(), 10.0);
  EXPECT_DOUBLE_EQ(road.height(Track::left, 11.0), 0.01);
}

TEST(CsvRoad, ReadsTheExampleFile) {
  const auto road = CsvRoad::from_file("data/roads/example_road.csv");
  EXPECT_DOUBLE_EQ(road.start_m(), 0.0);
  EXPECT_DOUBLE_EQ(road.end_m(), 50.0);
  EXPECT_NEAR(road.height(Track::left, 25.0), 0.04, 1e-12);
  EXPECT_NEAR(road.height(Track::right, 22.0), -0.03, 1e-12);
}

TEST(CsvRoad, ErrorsNameFileLineAndReason) {
  const std::string header = "distance_m,left_m,right_m\n";
  expect_error("non_numeric", header + "0,0,0\n1,abc,0\n", 3, "left_m is not a number");
  expect_error("trailing_garbage", header + "0,0,0\n1,0.01x,0\n", 3, "left_m is not a number");
  expect_error("empty_field", header + "0,0,0\n1,,0\n", 3, "left_m is not a number");
  expect_error("columns", header + "0,0,0\n1,0\n", 3, "expected 3 comma-separated columns");
  expect_error("too_many_columns", header + "0,0,0,0\n", 2, "got 4");
  expect_error("non_increasing", header + "0,0,0\n1,0,0\n# comment\n1,0,0\n", 5, "strictly increasing");
  expect_error("decreasing", header + "0,0,0\n2,0,0\n1,0,0\n", 4, "strictly increasing");
  expect_error("nan", header + "0,0,0\n1,0,nan\n", 3, "right_m is not finite");
  expect_error("nan_distance", header + "0,0,0\nNaN,0,0\n", 3, "distance_m is not finite");
  expect_error("header", "x,left_m,right_m\n0,0,0\n1,0,0\n", 1, "header must be 'distance_m,left_m,right_m'");
  expect_error("one_row", header + "0,0,0\n", 2, "at least two rows");
}

TEST(CsvRoad, MissingFileIsNamed) {
  try {
    CsvRoad::from_file("/nonexistent/road.csv");
    FAIL();
  } catch (const RoadFileError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/road.csv: cannot open"), std::string::npos)
        << error.what();
  }
}
