#include "semiactive/plant/full_car_plant.hpp"

#include <gtest/gtest.h>

#include "semiactive/damper/ideal_damper.hpp"
#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/plant/sensors.hpp"
#include "semiactive/road/road_segment.hpp"

namespace semiactive::plant {
namespace {

model::VehicleParameters sedan() {
  return io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml");
}

road::WheelRoad bump_road(const model::VehicleParameters& p,
                          road::TrackSelection tracks = road::TrackSelection::both) {
  road::BumpSegment bump;
  bump.start_m = 5.0;
  bump.length_m = 5.0;
  bump.height_m = 0.05;
  bump.tracks = tracks;
  return road::WheelRoad(road::make_road_profile({bump}), 20.0, p.wheelbase());
}

TEST(FullCarPlant, PassiveLinearDamperEqualsTheOpenLoopLinearModel) {
  // Linear, unclamped damper (nominal damping, no lag) on a flat road: the plant is the linear model,
  // whose free response the ZOH model gives exactly. The difference is RK4's error at 1 kHz.
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road(road::make_road_profile({}), 20.0, p.wheelbase());
  const model::DampingBounds b = model::DampingBounds::of(p);
  FullCarPlant plant(car, std::make_unique<damper::IdealDamper>(b, 0.0), road);
  model::StateVector x = model::StateVector::Zero();
  x(model::state::heave) = 0.02;
  x(model::state::velocity + model::state::roll) = 0.3;
  x(model::state::velocity + model::state::wheel_fl + 2) = -0.5;
  plant.reset(0.0, x);
  const model::DiscreteModel d = model::discretise(car, 0.005);
  model::StateVector linear = x;
  double largest = 0.0;
  for (int k = 0; k < 400; ++k) {
    plant.advance(0.005, b.nominal);
    linear = d.Ad * linear;
    largest = std::max(largest, (plant.state() - linear).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(largest, 1e-5 * x.cwiseAbs().maxCoeff());
}

TEST(FullCarPlant, EnergyBalanceOverABump) {
  // Work of the road through the tyres = change of the car's energy + energy the dampers dissipated.
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road = bump_road(p);
  const model::DampingBounds b = model::DampingBounds::of(p);
  FullCarPlant plant(car, std::make_unique<damper::IdealDamper>(b, 0.01), road);
  plant.reset(0.0);
  const double e0 = plant.energy();
  double peak_energy = 0.0;
  for (int k = 0; k < 600; ++k) {  // 3 s: over the bump and after it
    plant.advance(
        0.005, k % 40 < 20 ? model::CornerVector::Constant(b.c_max) : model::CornerVector::Constant(b.c_min));
    peak_energy = std::max(peak_energy, plant.energy());
  }
  ASSERT_GT(plant.road_work(), 1.0);  // the bump did work on the car
  const double balance = plant.road_work() - (plant.energy() - e0) - plant.dissipated_energy();
  EXPECT_LT(std::fabs(balance), 1e-6 * plant.road_work()) << "road work " << plant.road_work();
  EXPECT_GT(plant.dissipated_energy(), 0.0);
}

TEST(FullCarPlant, SymmetricBumpGivesNoRollAndLateralBumpGivesRoll) {
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const model::DampingBounds b = model::DampingBounds::of(p);
  const road::WheelRoad both = bump_road(p), left = bump_road(p, road::TrackSelection::left);
  FullCarPlant a(car, std::make_unique<damper::IdealDamper>(b, 0.0), both);
  FullCarPlant l(car, std::make_unique<damper::IdealDamper>(b, 0.0), left);
  double max_roll_a = 0.0, max_roll_l = 0.0, max_pitch_a = 0.0;
  for (int k = 0; k < 300; ++k) {
    a.advance(0.005, b.nominal);
    l.advance(0.005, b.nominal);
    max_roll_a = std::max(max_roll_a, std::fabs(a.state()(model::state::roll)));
    max_pitch_a = std::max(max_pitch_a, std::fabs(a.state()(model::state::pitch)));
    max_roll_l = std::max(max_roll_l, std::fabs(l.state()(model::state::roll)));
  }
  EXPECT_LT(max_roll_a, 1e-12);
  EXPECT_GT(max_pitch_a, 1e-3);
  EXPECT_GT(max_roll_l, 1e-3);
}

TEST(FullCarPlant, RejectsAControlPeriodThatIsNotAWholeNumberOfSteps) {
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road = bump_road(p);
  const model::DampingBounds b = model::DampingBounds::of(p);
  FullCarPlant plant(car, std::make_unique<damper::IdealDamper>(b, 0.0), road);
  EXPECT_THROW(plant.advance(0.0025, b.nominal), std::invalid_argument);
  EXPECT_THROW(FullCarPlant(car, std::make_unique<damper::IdealDamper>(b, 0.0), road, {.step = -1.0}),
               std::invalid_argument);
}

TEST(Sensors, MeasureTheChosenSetWithSeededNoise) {
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road = bump_road(p);
  const model::DampingBounds b = model::DampingBounds::of(p);
  FullCarPlant plant(car, std::make_unique<damper::IdealDamper>(b, 0.0), road);
  for (int k = 0; k < 60; ++k) plant.advance(0.005, b.nominal);  // on the bump
  // Exact measurements are the model's outputs with the actual damper force.
  for (auto set : {model::MeasurementSet::slides, model::MeasurementSet::production}) {
    const model::MeasurementMap m = car.measurements(set);
    const model::CornerVector u =
        plant.damper_force() - b.nominal.cwiseProduct(car.deflection_rate(plant.state()));
    const model::MeasurementVector expected = m.C * plant.state() + m.D1 * plant.road() + m.D2 * u;
    EXPECT_LT((Sensors::exact(plant, set) - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
  SensorSettings s;
  s.acceleration_noise = 0.1;
  s.position_noise = 1e-3;
  s.seed = 7;
  Sensors one(s), two(s);
  EXPECT_EQ(one.measure(plant), two.measure(plant));  // reproducible
  double sum = 0.0, sq = 0.0;
  const model::MeasurementVector truth = Sensors::exact(plant, s.set);
  for (int k = 0; k < 5000; ++k) {
    const double e = one.measure(plant)(0) - truth(0);
    sum += e;
    sq += e * e;
  }
  EXPECT_NEAR(sum / 5000, 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(sq / 5000), 0.1, 0.005);
}

}  // namespace
}  // namespace semiactive::plant
