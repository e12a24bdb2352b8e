// A build without IPOPT and CSDP (SEMIACTIVE_WITH_IPOPT=OFF, SEMIACTIVE_WITH_CSDP=OFF): the features that
// need them say they are unavailable, asking for them throws the documented message, and the Riccati
// design, which needs neither, still gives a gain with its poles in the design disk.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer_design/observer_design.hpp"
#include "semiactive/optimal/optimal_mpc.hpp"

namespace semiactive {
namespace {

using ::testing::HasSubstr;

struct Sedan {
  model::FullCarModel car{io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml")};
  model::DiscreteModel discrete = model::discretise(car, model::kDefaultSamplingPeriod);
};

TEST(WithoutBackends, OptimalMpcSaysItNeedsIpopt) {
  const Sedan s;
  EXPECT_FALSE(optimal::optimal_mpc_available());
  try {
    (void)optimal::make_optimal_mpc(
        s.car, s.discrete,
        optimal::OptimalMpcSettings{.cost = control::tuning_preset("slides", s.car.parameters())});
    ADD_FAILURE() << "optimal-mpc was made without IPOPT";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("optimal-mpc needs IPOPT: semiactive was configured without it"));
  }
}

TEST(WithoutBackends, LmiDesignSaysItNeedsCsdpAndTheRiccatiDesignWorks) {
  const Sedan s;
  EXPECT_FALSE(observer_design::lmi_design_available());
  observer::DesignSettings settings;
  settings.method = observer::DesignMethod::lmi;
  try {
    (void)observer_design::design_observer(s.car, s.discrete, settings);
    ADD_FAILURE() << "an LMI design was made without CSDP";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(),
                HasSubstr("the observer's LMI design needs CSDP: semiactive was configured without it"));
  }
  settings.method = observer::DesignMethod::riccati;
  const observer::ObserverGain gain = observer_design::design_observer(s.car, s.discrete, settings);
  EXPECT_EQ(gain.method, observer::DesignMethod::riccati);
  EXPECT_LT(gain.disk_distance, gain.radius);  // every pole of the error dynamics inside the design disk
}

}  // namespace
}  // namespace semiactive
