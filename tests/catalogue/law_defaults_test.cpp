// One default per law: a law built by name without a table (as `semiactive simulate --controller NAME`, the
// C interface and Python run it) is the law its settings' own default builds, command for command.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "../control/mpc_test_support.hpp"
#include "semiactive/catalogue/controller_factory.hpp"
#include "semiactive/control/classic_laws.hpp"
#include "semiactive/control/clipped_mpc.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/control/nonlinear_mpc.hpp"
#include "semiactive/optimal/optimal_mpc.hpp"

namespace semiactive::catalogue {
namespace {

using testing::SedanFixture;

/// Both laws give bit-identical commands along a transient (the passive car after a step under its left
/// wheels), every corner, every period.
void expect_same_law(control::Controller& by_name, control::Controller& by_default, const SedanFixture& f,
                     int periods = 40) {
  ASSERT_EQ(by_name.name(), by_default.name());
  const model::CornerVector w = f.step_road(0.03);
  for (int k = 1; k <= periods; ++k) {
    const model::StateVector x = f.passive_state_after_step(k, 0.03);
    const model::MeasurementVector y = model::MeasurementVector::Zero();
    const control::ControllerInput input{0.01 * k, &y, &x, &w, 20.0, nullptr};
    const control::DampingCommand a = by_name.compute(input), b = by_default.compute(input);
    for (int c = 0; c < 4; ++c) ASSERT_EQ(a.damping(c), b.damping(c)) << by_name.name() << " period " << k;
    ASSERT_EQ(a.fallback, b.fallback) << by_name.name() << " period " << k;
  }
}

TEST(LawDefaults, LpvMpcByNameIsLpvMpcSettings) {
  SedanFixture f;
  const model::VehicleParameters& vehicle = f.car.parameters();
  auto by_name = make_controller("lpv-mpc", f.context);
  const control::LpvMpcSettings defaults = control::lpv_mpc_settings(vehicle);
  // The tuning every user of lpv-mpc by name runs: the presets' horizon in blocks, the tyre-load term.
  EXPECT_EQ(defaults.cost.horizon, control::tuning_preset("balanced", vehicle).horizon);
  EXPECT_EQ(defaults.cost.input_blocks, control::tuning_preset("balanced", vehicle).input_blocks);
  EXPECT_GT(defaults.cost.tyre_load_weight, 0.0);
  EXPECT_GT(defaults.damper.time_constant, 0.0);  // the vehicle's valve
  const auto& law = dynamic_cast<const control::LpvMpc&>(*by_name);
  EXPECT_EQ(law.settings().cost.horizon, defaults.cost.horizon);
  EXPECT_EQ(law.settings().cost.input_blocks, defaults.cost.input_blocks);
  EXPECT_EQ(law.settings().cost.tyre_load_weight, defaults.cost.tyre_load_weight);
  EXPECT_EQ(law.settings().damper.time_constant, defaults.damper.time_constant);
  control::LpvMpc by_default(f.car, f.discrete, defaults);
  expect_same_law(*by_name, by_default, f);
}

TEST(LawDefaults, NmpcByNameIsNmpcSettings) {
  SedanFixture f;
  auto by_name = make_controller("nmpc", f.context);
  const control::NonlinearMpcSettings defaults = control::nmpc_settings(f.car.parameters());
  EXPECT_GT(defaults.damper.time_constant, 0.0);  // the vehicle's valve
  control::NonlinearMpc by_default(f.car, f.discrete.ts, defaults);
  expect_same_law(*by_name, by_default, f);
}

TEST(LawDefaults, LpvMpcExactByNameIsLpvMpcSettingsSolvedAccurately) {
  SedanFixture f;
  auto by_name = make_controller("lpv-mpc-exact", f.context);
  control::LpvMpcSettings s = control::lpv_mpc_settings(f.car.parameters());
  s.method = control::LpvMpcMethod::accurate;
  control::LpvMpc by_default(f.car, f.discrete, s);
  expect_same_law(*by_name, by_default, f, 10);
}

TEST(LawDefaults, ClippedMpcByNameIsTheRealTimeTuning) {
  SedanFixture f;
  auto by_name = make_controller("clipped-mpc", f.context);
  control::ClippedMpc by_default(f.car, f.discrete,
                                 control::tuning_preset(control::kRealtimeMpcTuning, f.car.parameters()));
  expect_same_law(*by_name, by_default, f);
}

TEST(LawDefaults, ClassicLawsByNameAreTheirSettingsDefaults) {
  SedanFixture f;
  using control::PassiveSettings;
  std::vector<std::pair<std::string, std::unique_ptr<control::Controller>>> laws;
  laws.emplace_back("passive", control::make_passive(f.car, {PassiveSettings::Level::nominal}));
  laws.emplace_back("soft", control::make_passive(f.car, {PassiveSettings::Level::soft}));
  laws.emplace_back("hard", control::make_passive(f.car, {PassiveSettings::Level::hard}));
  laws.emplace_back("skyhook", control::make_skyhook(f.car, control::SkyhookSettings{}));
  laws.emplace_back("skyhook-continuous", control::make_skyhook(f.car, {.continuous = true}));
  laws.emplace_back("groundhook", control::make_groundhook(f.car, control::GroundhookSettings{}));
  laws.emplace_back("groundhook-continuous", control::make_groundhook(f.car, {.continuous = true}));
  laws.emplace_back("hybrid", control::make_hybrid(f.car, control::HybridSettings{}));
  laws.emplace_back("add", control::make_add(f.car));
  laws.emplace_back("sh-add", control::make_sh_add(f.car, control::ShAddSettings{}));
  for (auto& [name, by_default] : laws) {
    SCOPED_TRACE(name);
    auto by_name = make_controller(name, f.context);
    expect_same_law(*by_name, *by_default, f);
  }
}

TEST(LawDefaults, OptimalMpcByNameIsTheSlidesTuning) {
  if (!optimal::optimal_mpc_available()) GTEST_SKIP() << "built without IPOPT";
  SedanFixture f;
  auto by_name = make_controller("optimal-mpc", f.context);
  auto by_default = optimal::make_optimal_mpc(
      f.car, f.discrete, {.cost = control::tuning_preset(optimal::kOptimalMpcTuning, f.car.parameters())});
  expect_same_law(*by_name, *by_default, f, 3);
}

}  // namespace
}  // namespace semiactive::catalogue
