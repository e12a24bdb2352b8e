// One control period everywhere: a scenario with sensor faults run by the simulator, and the same
// measurements fed to the C interface as an ECU gets them, give the same commands bit for bit, and the same
// fallbacks for the same reasons, for every real-time law and both estimators.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/metrics/simulation_log.hpp"
#include "semiactive/realtime_catalogue/realtime_laws.hpp"
#include "semiactive/semiactive.h"
#include "semiactive/sim/closed_loop.hpp"
#include "semiactive/sim/scenario.hpp"

namespace semiactive {
namespace {

const char* const kCorners[] = {"fl", "fr", "rl", "rr"};

sim::Fault fault(sim::FaultKind kind, double start, double end, int sensor) {
  sim::Fault f;
  f.kind = kind;
  f.start_s = start;
  f.end_s = end;
  f.sensor = sensor;
  return f;
}

/// The slides' bumps, 3 s, estimated from the measurements, with a fault of each kind the check and the
/// divergence test see: spikes of 500 m/s^2 (beyond the car's range), a wheel sensor drifting 1 m/s (beyond
/// it after 0.3 s), every sensor lost, a stuck accelerometer, a smaller drift the estimator sees.
sim::Scenario faulty_scenario(sim::ObserverKind kind, double acceleration_noise, double position_noise,
                              bool er_damper) {
  sim::Scenario s = sim::load_scenario(io::data_directory() / "scenarios" / "slides-bumps.toml");
  if (er_damper) s.damper = sim::DamperKind::er;
  s.duration_s = 3.0;
  s.estimation = sim::Estimation::observer;
  s.observer = kind;
  s.sensors.acceleration_noise = acceleration_noise;
  s.sensors.position_noise = position_noise;
  sim::Fault spikes = fault(sim::FaultKind::sensor_spikes, 0.5, 1.0, 1);
  spikes.amplitude = 500.0;
  spikes.rate = 20.0;
  sim::Fault wheel = fault(sim::FaultKind::sensor_drift, 1.1, 1.6, 5);
  wheel.drift = 1.0;
  sim::Fault accel = fault(sim::FaultKind::sensor_drift, 2.4, 3.0, 0);
  accel.drift = 20.0;
  s.faults = {spikes, wheel, fault(sim::FaultKind::sensor_dropout, 1.8, 1.9, -1),
              fault(sim::FaultKind::sensor_stuck, 2.0, 2.3, 2), accel};
  return s;
}

TEST(OnePeriod, TheSimulatorAndTheCInterfaceCommandTheSameUnderFaults) {
  const std::string vehicle = (io::data_directory() / "vehicles" / "sedan.toml").string();
  struct Case {
    sim::ObserverKind kind;
    const char* text;
    double acceleration_noise, position_noise;
    bool er_damper;
  };
  // The gain observer with the design's noise (the shipped gain), the Kalman filter on noisy sensors, and
  // the ER damper in the car, which the ECU's settings name: its filter and its laws model it as the
  // simulator's do.
  const Case cases[] = {
      {sim::ObserverKind::gain, "[control]\nts = 0.005\nmeasurements = \"slides\"\nobserver = \"gain\"\n",
       0.0, 0.0, false},
      {sim::ObserverKind::kalman,
       "[control]\nts = 0.005\nmeasurements = \"slides\"\nobserver = \"kalman\"\n"
       "[sensors]\nacceleration_noise = 0.05\nposition_noise = 0.0005\n",
       0.05, 5e-4, false},
      {sim::ObserverKind::kalman,
       "[control]\nts = 0.005\nmeasurements = \"slides\"\nobserver = \"kalman\"\n"
       "[control.er_damper]\n"
       "[sensors]\nacceleration_noise = 0.05\nposition_noise = 0.0005\n",
       0.05, 5e-4, true}};
  for (const Case& c : cases) {
    const sim::Scenario s = faulty_scenario(c.kind, c.acceleration_noise, c.position_noise, c.er_damper);
    for (const realtime_catalogue::ControllerInfo& law :
         realtime_catalogue::realtime_controller_catalogue()) {
      const std::string what = law.name +
                               (c.kind == sim::ObserverKind::gain ? ", gain observer" : ", Kalman") +
                               (c.er_damper ? ", ER damper" : "");
      const metrics::SimulationLog log = sim::run_closed_loop(s, law.name).control;
      semiactive_controller* unit = nullptr;
      ASSERT_EQ(semiactive_create(vehicle.c_str(), c.text, law.name.c_str(), &unit), SEMIACTIVE_OK)
          << what << ": " << semiactive_last_error();
      ASSERT_EQ(semiactive_set_speed(unit, s.speed_mps), SEMIACTIVE_OK);
      std::size_t y_col[8], damping_col[4], command_col[4];
      for (int i = 0; i < 4; ++i) {
        y_col[i] = log.index(std::string("measured_acceleration_") + kCorners[i]);
        y_col[4 + i] = log.index(std::string("measured_position_") + kCorners[i]);
        damping_col[i] = log.index(std::string("damping_") + kCorners[i]);
        command_col[i] = log.index(std::string("command_") + kCorners[i]);
      }
      const std::size_t time = log.index("time"), reasons = log.index("fallback_reasons");
      long measurement_fallbacks = 0, resets = 0;
      for (std::size_t k = 0; k < log.rows(); ++k) {
        double y[8], in_force[4], d[4];
        for (int i = 0; i < 8; ++i) y[i] = log.at(k, y_col[i]);
        for (int i = 0; i < 4; ++i) in_force[i] = log.at(k, damping_col[i]);
        const semiactive_status status = semiactive_step_measured(unit, y, in_force, log.at(k, time), d);
        semiactive_step_status st;
        semiactive_get_status(unit, &st);
        ASSERT_EQ(status, st.fallback ? SEMIACTIVE_FALLBACK : SEMIACTIVE_OK) << what << ", period " << k;
        ASSERT_EQ(static_cast<double>(st.fallback_reasons), log.at(k, reasons)) << what << ", period " << k;
        for (int i = 0; i < 4; ++i) ASSERT_EQ(d[i], log.at(k, command_col[i])) << what << ", period " << k;
        measurement_fallbacks = st.measurement_fallbacks;
        resets = st.estimator_resets;
      }
      // The faults reached the check: about 10 spikes, 0.18 s of a wheel beyond range, 0.1 s of silence.
      EXPECT_GE(measurement_fallbacks, 5 + 30 + 20) << what;
      EXPECT_GE(resets, 1) << what;  // and the divergence test (measured: 4-5 resets a run)
      semiactive_destroy(unit);
    }
  }
}

}  // namespace
}  // namespace semiactive
