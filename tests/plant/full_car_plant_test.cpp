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
                          road::TrackSelection tracks = road::TrackSelection::both, double length_m = 5.0,
                          double height_m = 0.05) {
  road::BumpSegment bump;
  bump.start_m = 5.0;
  bump.length_m = length_m;
  bump.height_m = height_m;
  bump.tracks = tracks;
  return road::WheelRoad(road::make_road_profile({bump}), 20.0, p.wheelbase());
}

/// A short, high bump at 72 km/h: the wheels are thrown off the road and the suspension hits its stops.
road::WheelRoad steep_bump_road(const model::VehicleParameters& p) {
  return bump_road(p, road::TrackSelection::both, 1.0, 0.12);
}

constexpr PlantSettings kLinear{.step = 0.001, .tyre_contact = false, .bump_stops = false};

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

TEST(FullCarPlant, EnergyBalanceClosesWithWheelLiftOffAndStopContacts) {
  // The contact and stop forces are conservative: their potentials enter energy(), so the balance
  // closes as for the linear car, to RK4's error at the kinks of the force laws, which falls with the step.
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road = steep_bump_road(p);
  const model::DampingBounds b = model::DampingBounds::of(p);
  double imbalance[2] = {0.0, 0.0};
  for (int fine = 0; fine < 2; ++fine) {
    FullCarPlant plant(car, std::make_unique<damper::IdealDamper>(b, 0.01), road,
                       {.step = fine ? 0.00025 : 0.001});
    plant.reset(0.0);
    const double e0 = plant.energy();
    bool lifted = false, stopped = false;
    for (int k = 0; k < 600; ++k) {
      plant.advance(0.005, k % 40 < 20 ? model::CornerVector::Constant(b.c_max)
                                       : model::CornerVector::Constant(b.c_min));
      lifted = lifted || plant.tyre_force().minCoeff() == 0.0;
      stopped = stopped || plant.stop_force().cwiseAbs().maxCoeff() > 0.0;
    }
    ASSERT_TRUE(lifted);
    ASSERT_TRUE(stopped);
    const double balance = plant.road_work() - (plant.energy() - e0) - plant.dissipated_energy();
    imbalance[fine] = std::fabs(balance) / plant.road_work();
  }
  EXPECT_LT(imbalance[0], 1e-3);
  EXPECT_LT(imbalance[1], 0.25 * imbalance[0]);  // at least first order in the step
}

TEST(FullCarPlant, WheelsLeaveTheRoadOnASteepBumpAndLandAgain) {
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road = steep_bump_road(p);
  const model::DampingBounds b = model::DampingBounds::of(p);
  FullCarPlant contact(car, std::make_unique<damper::IdealDamper>(b, 0.0), road);
  FullCarPlant linear(car, std::make_unique<damper::IdealDamper>(b, 0.0), road, kLinear);
  const model::CornerValues load = p.static_tyre_load();
  int airborne_steps = 0;
  double least_force = 0.0, least_linear = 0.0;
  for (int k = 0; k < 800; ++k) {
    contact.advance(0.005, b.nominal);
    linear.advance(0.005, b.nominal);
    const model::CornerVector f = contact.tyre_force();
    EXPECT_GE(f.minCoeff(), 0.0);  // the road can only push
    if (f(0) == 0.0) ++airborne_steps;
    least_force = std::min(least_force, f.minCoeff());
    least_linear = std::min(least_linear, linear.tyre_force().minCoeff());
  }
  EXPECT_GT(airborne_steps, 2);      // the front-left wheel was off the road for over 10 ms
  EXPECT_LT(least_linear, -1000.0);  // where the linear tyre would have pulled the car down
  // Landed and at rest again: back on the static load.
  for (int c = 0; c < model::kCorners; ++c) EXPECT_NEAR(contact.tyre_force()(c), load[c], 1e-2 * load[c]);
}

TEST(FullCarPlant, StopsActOnlyBeyondTheClearanceAndLimitTheTravel) {
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  // A long, high bump: a slow, large deflection of the suspension.
  const road::WheelRoad road = bump_road(p, road::TrackSelection::both, 3.0, 0.25);
  const model::DampingBounds b = model::DampingBounds::of(p);
  FullCarPlant stops(car, std::make_unique<damper::IdealDamper>(b, 0.0), road,
                     {.step = 0.001, .tyre_contact = false, .bump_stops = true});
  FullCarPlant free(car, std::make_unique<damper::IdealDamper>(b, 0.0), road, kLinear);
  double peak_stops = 0.0, peak_free = 0.0;
  const double clearance = p.damper.travel_limit;
  for (int k = 0; k < 600; ++k) {
    stops.advance(0.005, b.nominal);
    free.advance(0.005, b.nominal);
    const model::CornerVector z = car.deflection(stops.state()), f = stops.stop_force();
    for (int c = 0; c < model::kCorners; ++c) {
      if (std::fabs(z(c)) <= clearance) {
        EXPECT_EQ(f(c), 0.0);
      } else {
        EXPECT_GT(f(c) * z(c), 0.0);  // pushes back towards the clearance
      }
    }
    peak_stops = std::max(peak_stops, car.deflection(stops.state()).cwiseAbs().maxCoeff());
    peak_free = std::max(peak_free, car.deflection(free.state()).cwiseAbs().maxCoeff());
  }
  ASSERT_GT(peak_free, clearance + 0.03);  // the free suspension goes well past its travel
  EXPECT_GT(peak_stops, clearance);
  EXPECT_LT(peak_stops - clearance, 0.5 * (peak_free - clearance));
}

TEST(FullCarPlant, SwitchedOffNonlinearitiesRecoverTheLinearModel) {
  // A free response large enough to lift the wheels and reach the stops: the switched-off plant is the
  // linear model (to RK4's error), the default one departs from it.
  const model::VehicleParameters p = sedan();
  const model::FullCarModel car(p);
  const road::WheelRoad road(road::make_road_profile({}), 20.0, p.wheelbase());
  const model::DampingBounds b = model::DampingBounds::of(p);
  model::StateVector x = model::StateVector::Zero();
  x(model::state::heave) = 0.15;
  x(model::state::velocity + model::state::wheel_fl) = 2.0;
  FullCarPlant linear(car, std::make_unique<damper::IdealDamper>(b, 0.0), road, kLinear);
  FullCarPlant nonlinear(car, std::make_unique<damper::IdealDamper>(b, 0.0), road);
  linear.reset(0.0, x);
  nonlinear.reset(0.0, x);
  const model::DiscreteModel d = model::discretise(car, 0.005);
  model::StateVector reference = x;
  double largest = 0.0, departure = 0.0;
  for (int k = 0; k < 200; ++k) {
    linear.advance(0.005, b.nominal);
    nonlinear.advance(0.005, b.nominal);
    reference = d.Ad * reference;
    largest = std::max(largest, (linear.state() - reference).cwiseAbs().maxCoeff());
    departure = std::max(departure, (nonlinear.state() - reference).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(largest, 1e-5 * x.cwiseAbs().maxCoeff());
  EXPECT_GT(departure, 1e-2);
}

TEST(TyreContact, ForceIsTheSlopeOfItsEnergyAndNeverPulls) {
  const TyreContact tyre{175500.0, 3500.0, true};
  for (double d = -0.05; d <= 0.05; d += 0.0037) {
    const double h = 1e-7;
    const double slope = (tyre.energy(d + h) - tyre.energy(d - h)) / (2 * h);
    EXPECT_NEAR(slope, tyre.force(d), 1e-5 * std::max(1.0, std::fabs(tyre.force(d))));
    EXPECT_GE(tyre.total_force(d), 0.0);
  }
  EXPECT_DOUBLE_EQ(tyre.total_force(-0.05), 0.0);
  EXPECT_DOUBLE_EQ(tyre.force(0.01), 1755.0);
  const TyreContact linear{175500.0, 3500.0, false};
  EXPECT_LT(linear.total_force(-0.05), 0.0);
}

TEST(BumpStop, ProgressiveElasticForceBeyondTheClearanceOnly) {
  const BumpStop stop{0.08, 1.0e5, 0.01};
  for (double z = -0.15; z <= 0.15; z += 0.0041) {
    const double h = 1e-7;
    const double slope = (stop.energy(z + h) - stop.energy(z - h)) / (2 * h);
    EXPECT_NEAR(slope, stop.force(z), 1e-5 * std::max(1.0, std::fabs(stop.force(z))));
    if (std::fabs(z) <= 0.08) {
      EXPECT_EQ(stop.force(z), 0.0);
    }
  }
  EXPECT_DOUBLE_EQ(stop.force(-0.09), -stop.force(0.09));  // bump and rebound alike
  // Progressive: the stiffness grows with the penetration.
  const double k1 = (stop.force(0.0901) - stop.force(0.0899)) / 2e-4;
  const double k2 = (stop.force(0.1101) - stop.force(0.1099)) / 2e-4;
  EXPECT_NEAR(k1, 1.0e5 * (1 + 2 * 0.01 / 0.01), 1.0);
  EXPECT_GT(k2, 2.0 * k1);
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
