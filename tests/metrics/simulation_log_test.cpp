#include "semiactive/metrics/simulation_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace semiactive::metrics {
namespace {

TEST(SimulationLog, CsvIsWrittenWholeOrNotAtAll) {
  SimulationLog log({"a", "b"}, 2);
  const double r1[] = {1.0, 2.5}, r2[] = {-3.0, 1e-300};
  log.append(r1);
  log.append(r2);
  const auto file = std::filesystem::temp_directory_path() / "semiactive_log_test" / "log.csv";
  log.write_csv(file);
  std::ifstream in(file);
  std::string header, first, second;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(header, "a,b");
  EXPECT_EQ(first, "1,2.5");
  EXPECT_EQ(second, "-3,1e-300");
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".partial"));
  const double bad[] = {1.0};
  EXPECT_THROW(log.append(bad), std::invalid_argument);
  EXPECT_THROW(log.column("c"), std::out_of_range);
}

}  // namespace
}  // namespace semiactive::metrics
