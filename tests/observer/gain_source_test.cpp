#include "semiactive/observer_design/gain_source.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "observer_fixtures.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer_design/gain_file.hpp"

namespace semiactive {
namespace {

using ::testing::HasSubstr;

observer_design::GainRequest riccati_request() {
  observer_design::GainRequest request;
  request.design = testing::settings_for(model::MeasurementSet::production, observer::DesignMethod::riccati);
  request.origin = "car.toml: control.observer_gain";
  return request;
}

TEST(GainSource, TheSameRequestGivesTheGainOfTheFirst) {
  const model::FullCarModel& car = testing::sedan();
  const model::DiscreteModel discrete =
      model::discretise(car, model::kDefaultSamplingPeriod, model::MeasurementSet::production);
  const observer::ObserverGain first = observer_design::observer_gain_for(riccati_request(), car, discrete);
  const observer::ObserverGain second = observer_design::observer_gain_for(riccati_request(), car, discrete);
  EXPECT_EQ(first.method, observer::DesignMethod::riccati);
  EXPECT_EQ((first.L - second.L).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(first.design_seconds, second.design_seconds);  // made once, not designed again
}

TEST(GainSource, AGainFileOfAnotherPeriodIsRefusedNamingTheRequestAndTheFile) {
  const model::FullCarModel& car = testing::sedan();
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "semiactive_gain_source.json";
  observer_design::save_gain(
      testing::sedan_gain(model::MeasurementSet::production, observer::DesignMethod::riccati), file);
  observer_design::GainRequest request = riccati_request();
  request.file = file;
  const model::DiscreteModel same =
      model::discretise(car, model::kDefaultSamplingPeriod, model::MeasurementSet::production);
  EXPECT_EQ((observer_design::observer_gain_for(request, car, same).L -
             testing::sedan_gain(model::MeasurementSet::production, observer::DesignMethod::riccati).L)
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  const model::DiscreteModel slower =
      model::discretise(car, 2.0 * model::kDefaultSamplingPeriod, model::MeasurementSet::production);
  try {
    (void)observer_design::observer_gain_for(request, car, slower);
    FAIL() << "a gain of another period was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("car.toml: control.observer_gain: " + file.string() + ": designed for Ts = "));
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace semiactive
