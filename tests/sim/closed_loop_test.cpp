#include "semiactive/sim/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/metrics/closed_loop_metrics.hpp"
#include "semiactive/metrics/iso2631_weighting.hpp"
#include "semiactive/metrics/signal_statistics.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer_design/gain_file.hpp"
#include "semiactive/observer_design/observer_design.hpp"
#include "semiactive/sim/observer_estimator.hpp"
#include "semiactive/sim/scenario_override.hpp"

namespace semiactive::sim {
namespace {

Scenario slides() {
  return load_scenario(io::data_directory() / "scenarios" / "slides-bumps.toml");
}

TEST(ClosedLoop, LogHoldsOneRowPerStepAndTheRoadReachesTheRearAfterTheWheelbase) {
  Scenario s = slides();
  s.duration_s = 2.0;
  const metrics::SimulationLog log = run_closed_loop(s, "passive").control;
  ASSERT_EQ(log.rows(), 400u);
  EXPECT_EQ(log.columns(), log_columns());
  const std::vector<double> t = log.column("time"), front = log.column("z_r_fl"), rear = log.column("z_r_rl");
  // First step where each wheel leaves the ground level.
  auto first = [&](const std::vector<double>& z) {
    for (std::size_t i = 0; i < z.size(); ++i)
      if (z[i] > 1e-6) return t[i];
    return -1.0;
  };
  EXPECT_NEAR(first(rear) - first(front), s.vehicle.wheelbase() / s.speed_mps, s.ts);
}

TEST(ClosedLoop, CommandsStayAdmissibleAndForcesDissipative) {
  for (const char* controller :
       {"skyhook", "groundhook", "add", "sh-add", "hybrid", "skyhook-continuous", "nmpc"}) {
    const metrics::ClosedLoopLog run = run_closed_loop(slides(), controller);
    const model::VehicleParameters& p = slides().vehicle;
    // Between control instants too: the plant-rate log sees every integration step.
    for (const metrics::SimulationLog* log : {&run.control, &run.plant}) {
      for (int c = 0; c < 4; ++c) {
        const std::string corner(model::kCornerNames[c]);
        const auto command = log->column("command_" + corner), force = log->column("damper_force_" + corner),
                   rate = log->column("deflection_rate_" + corner);
        for (std::size_t i = 0; i < command.size(); ++i) {
          ASSERT_GE(command[i], p.damper.c_min) << controller;
          ASSERT_LE(command[i], p.damper.c_max) << controller;
          ASSERT_GE(force[i] * rate[i], 0.0) << controller;
        }
      }
    }
    const metrics::ClosedLoopMetrics m = metrics::closed_loop_metrics(run, p);
    EXPECT_EQ(m.commands_outside_bounds, 0) << controller;
    EXPECT_EQ(m.fallback_steps, 0) << controller;
  }
}

TEST(ClosedLoop, TheNonlinearMpcWithTheRoadSensorBeatsShAddOnTheBumpsAtNoWorseRoll) {
  // The field's expectation of a preview MPC that predicts its damper (docs/mpc.md): on the study's bumps
  // (ER damper, Kalman filter, noisy sensors), with a look-ahead sensor over its horizon, nmpc's W_k comfort
  // is clearly better than SH-ADD's (the best classic law there) at a roll no worse, and far better than
  // passive's.
  const Scenario s =
      load_scenario(io::data_directory() / "study" / "slides-bumps.toml",
                    {ScenarioOverride("scenario.duration", toml::value<double>(5.5)),
                     ScenarioOverride("preview.distance", toml::value<double>(12.0)),
                     ScenarioOverride("preview.noise", toml::value<double>(0.002)),
                     ScenarioOverride("controllers.nmpc.preview", toml::value<std::string>("look-ahead"))});
  const auto metrics = [&](const char* controller) {
    return metrics::closed_loop_metrics(run_closed_loop(s, controller), s.vehicle);
  };
  const metrics::ClosedLoopMetrics passive = metrics("passive"), sh_add = metrics("sh-add"),
                                   nmpc = metrics("nmpc");
  EXPECT_EQ(nmpc.fallback_steps, 0);
  EXPECT_LT(nmpc.heave_acceleration_wk_rms, 0.9 * sh_add.heave_acceleration_wk_rms);
  EXPECT_LT(nmpc.heave_acceleration_wk_rms, 0.75 * passive.heave_acceleration_wk_rms);
  EXPECT_LE(nmpc.roll_rms, sh_add.roll_rms);
}

TEST(ClosedLoop, AKalmanFilterThatModelsTheErDamperEstimatesItsRatesAndLetsLpvMpcBeatShAdd) {
  // The study's bumps (ER damper, noisy sensors): the filter that models the ER force law (the default,
  // kalman_force_law = "plant") estimates the deflection rates better than the one that takes F = c v, and
  // with it lpv-mpc's W_k comfort is within 8 % of its comfort on the true state (measured 5.8 %: the
  // schedule along the plan reads the estimate over the whole horizon; 12 % with F = c v) and 10 % below
  // SH-ADD's, at a roll no worse.
  const auto run = [](const char* controller, const char* force_law, const char* estimation) {
    const Scenario s =
        load_scenario(io::data_directory() / "study" / "slides-bumps.toml",
                      {ScenarioOverride("scenario.duration", toml::value<double>(5.5)),
                       ScenarioOverride("control.estimation", toml::value<std::string>(estimation)),
                       ScenarioOverride("control.kalman_force_law", toml::value<std::string>(force_law))});
    return metrics::closed_loop_metrics(run_closed_loop(s, controller), s.vehicle);
  };
  const metrics::ClosedLoopMetrics er = run("lpv-mpc", "plant", "observer"),
                                   linear = run("lpv-mpc", "linear", "observer"),
                                   truth = run("lpv-mpc", "plant", "true-state"),
                                   sh_add = run("sh-add", "plant", "observer");
  EXPECT_LT(er.deflection_rate_error_rms, 0.8 * linear.deflection_rate_error_rms);
  EXPECT_LT(er.heave_acceleration_wk_rms, 1.08 * truth.heave_acceleration_wk_rms);
  EXPECT_LT(er.heave_acceleration_wk_rms, 0.9 * sh_add.heave_acceleration_wk_rms);
  EXPECT_LE(er.roll_rms, sh_add.roll_rms);
  EXPECT_LT(er.heave_acceleration_wk_rms, linear.heave_acceleration_wk_rms);
  try {
    run("lpv-mpc", "cubic", "observer");
    ADD_FAILURE() << "kalman_force_law = \"cubic\" accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kalman_force_law"), std::string::npos) << e.what();
  }
}

TEST(ClosedLoop, EnergyBalanceHoldsOverTheRun) {
  const metrics::SimulationLog log = run_closed_loop(slides(), "skyhook").plant;
  const std::size_t last = log.rows() - 1;
  const double work = log.at(last, log.index("road_work"));
  const double stored = log.at(last, log.index("energy")) - log.at(0, log.index("energy"));
  const double dissipated = log.at(last, log.index("dissipated_energy"));
  EXPECT_GT(work, 10.0);
  EXPECT_NEAR(work, stored + dissipated, 1e-6 * work);
}

TEST(ClosedLoop, SkyhookReducesRollAndSoftDampingRaisesIt) {
  // The field's expectations on the lateral bump: the sky-hook law damps the body's roll better than
  // the passive car, soft damping worse.
  auto roll = [](const char* controller) {
    return metrics::closed_loop_metrics(run_closed_loop(slides(), controller), slides().vehicle).roll_rms;
  };
  const double passive = roll("passive");
  EXPECT_LT(roll("skyhook"), passive);
  EXPECT_GT(roll("soft"), passive);
}

TEST(ClosedLoop, RunsOnTheObserversEstimatesWithNoisySensors) {
  Scenario s = slides();
  s.estimation = Estimation::observer;
  s.sensors.acceleration_noise = 0.05;
  s.sensors.position_noise = 5e-4;
  const metrics::ClosedLoopLog run = run_closed_loop(s, "sh-add");
  const metrics::SimulationLog& log = run.control;
  const metrics::ClosedLoopMetrics m = metrics::closed_loop_metrics(run, s.vehicle);
  for (double ok : log.column("estimate_ok")) ASSERT_EQ(ok, 1.0);
  EXPECT_EQ(m.commands_outside_bounds, 0);
  // The estimate follows the road: its error is well below the 5 cm bumps, and the estimated roll
  // differs from the true one by less than the roll itself on the lateral bump.
  EXPECT_LT(m.road_error_rms, 0.01);
  EXPECT_GT(m.road_error_rms, 0.0);
  EXPECT_LT(m.roll_error_rms, m.roll_peak);
  // Same seed, same run.
  const metrics::SimulationLog again = run_closed_loop(s, "sh-add").control;
  EXPECT_EQ(again.column("command_fl"), log.column("command_fl"));
}

TEST(ClosedLoop, RunsOnTheKalmanFiltersEstimatesAndTheyBeatTheDefaultGainsOnTheBumps) {
  // The slides' scenario (ideal damper) with noisy sensors, clipped-mpc switching the dampers: the
  // time-varying Kalman filter's road, roll and deflection-rate errors against the default nominal gain's.
  Scenario s = slides();
  s.estimation = Estimation::observer;
  s.sensors.acceleration_noise = 0.05;
  s.sensors.position_noise = 5e-4;
  s.observer = ObserverKind::gain;
  const metrics::ClosedLoopMetrics gain =
      metrics::closed_loop_metrics(run_closed_loop(s, "clipped-mpc"), s.vehicle);
  s.observer = ObserverKind::kalman;
  const metrics::ClosedLoopLog run = run_closed_loop(s, "clipped-mpc");
  const metrics::SimulationLog& log = run.control;
  const metrics::ClosedLoopMetrics kalman = metrics::closed_loop_metrics(run, s.vehicle);
  for (double ok : log.column("estimate_ok")) ASSERT_EQ(ok, 1.0);
  EXPECT_EQ(kalman.commands_outside_bounds, 0);
  EXPECT_GT(kalman.road_error_rms, 0.0);
  EXPECT_LT(kalman.road_error_rms, 0.5 * gain.road_error_rms);
  EXPECT_LT(kalman.roll_error_rms, 0.5 * gain.roll_error_rms);
  EXPECT_LT(kalman.deflection_rate_error_rms, 0.5 * gain.deflection_rate_error_rms);
}

TEST(ObserverGainForScenario, IsTheShippedDefaultGainWhenTheSettingsMatchElseADesign) {
  // The study's slides scenario (ER damper, noise 0.05 m/s^2 and 0.5 mm, default [observer] settings)
  // gets the shipped nominal gain as it is in the file; other noise levels get a gain designed for them.
  Scenario s = load_scenario(io::data_directory() / "study" / "slides-bumps.toml");
  ASSERT_EQ(s.estimation, Estimation::observer);
  s.observer = ObserverKind::gain;  // the default is the Kalman filter
  const model::FullCarModel car(s.vehicle);
  const observer::ObserverGain shipped =
      observer_design::load_gain(io::data_directory() / "observers" / "sedan_slides_lambda1.json");
  const observer::ObserverGain g = scenario_observer_gain(s, car);
  EXPECT_EQ(g.damping, observer::DampingDesign::nominal);
  EXPECT_DOUBLE_EQ(g.radius, 0.6);
  EXPECT_EQ((g.L - shipped.L).cwiseAbs().maxCoeff(), 0.0);
  s.sensors.acceleration_noise = 0.2;  // four times noisier accelerometers: a slower, different gain
  if (!observer_design::lmi_design_available()) {  // no shipped gain for these settings, and no design
    EXPECT_THROW((void)scenario_observer_gain(s, car), std::runtime_error);
    return;
  }
  const observer::ObserverGain other = scenario_observer_gain(s, car);
  EXPECT_DOUBLE_EQ(other.noise_accel, 0.2);
  EXPECT_GT((other.L - shipped.L).cwiseAbs().maxCoeff(), 1e-3 * shipped.L.cwiseAbs().maxCoeff());
  EXPECT_LT(other.disk_distance, other.radius);
}

TEST(ClosedLoopMetrics, KnownSignalsGiveKnownIndices) {
  // Synthetic logs of 10 s: heave acceleration a sine of amplitude 2 m/s^2 at 5 Hz at the plant rate (1 kHz),
  // roll 1 mrad constant; one control row per 5 ms with the controller's time.
  const std::vector<std::string> columns = log_columns();
  metrics::ClosedLoopLog run{metrics::SimulationLog(columns, 2000), metrics::SimulationLog(columns, 10000),
                             0.005, 0.001};
  std::vector<double> row(columns.size(), 0.0);
  const std::size_t time = run.plant.index("time"), heave = run.plant.index("heave_acceleration"),
                    heave_start = run.plant.index("heave_acceleration_start"),
                    roll = run.plant.index("theta"), step_time = run.plant.index("controller_time_us");
  for (int i = 1; i <= 10000; ++i) {
    row[time] = i * 0.001;
    row[heave] = 2.0 * std::sin(2 * M_PI * 5.0 * i * 0.001);  // a continuous signal: both sides agree
    row[heave_start] = 2.0 * std::sin(2 * M_PI * 5.0 * (i - 1) * 0.001);
    row[roll] = 1e-3;
    run.plant.append(row);
  }
  for (int k = 0; k < 2000; ++k) {
    row[time] = k * 0.005;
    row[heave] = 1e3;  // the control log's samples are not what the comfort indices read
    row[step_time] = k % 100 == 0 ? 50.0 : 5.0;
    run.control.append(row);
  }
  const model::VehicleParameters p = io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml");
  const metrics::ClosedLoopMetrics m = metrics::closed_loop_metrics(run, p);
  EXPECT_NEAR(m.heave_acceleration_rms, 2.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(m.heave_acceleration_peak, 2.0, 1e-9);
  // The weighted RMS is the weighting's gain at 5 Hz times the RMS (the filter settles in the first second).
  EXPECT_NEAR(m.heave_acceleration_wk_rms, metrics::wk_magnitude(5.0) * std::sqrt(2.0), 0.05);
  EXPECT_NEAR(m.roll_rms, 1e-3, 1e-15);
  EXPECT_NEAR(m.controller_time_max_us, 50.0, 1e-12);
  EXPECT_NEAR(m.controller_time_p50_us, 5.0, 1e-12);
  EXPECT_EQ(m.steps, 2000);
  EXPECT_DOUBLE_EQ(m.plant_rate_hz, 1000.0);
  EXPECT_FALSE(m.travel_limit_exceeded);
  metrics::ClosedLoopLog empty{metrics::SimulationLog(columns), metrics::SimulationLog(columns), 0.005,
                               0.001};
  EXPECT_THROW(metrics::closed_loop_metrics(empty, p), std::invalid_argument);
}

TEST(ClosedLoop, PlantLogHoldsEveryIntegrationStepAndMeetsTheControlLogAtTheInstants) {
  Scenario s = slides();
  s.duration_s = 1.5;
  const metrics::ClosedLoopLog run = run_closed_loop(s, "sh-add");
  const long substeps = std::lround(s.ts / s.plant.step);
  ASSERT_EQ(run.plant.rows(), run.control.rows() * static_cast<std::size_t>(substeps));
  EXPECT_EQ(run.plant.columns(), run.control.columns());
  const std::size_t time = run.plant.index("time"), zs = run.plant.index("z_s"),
                    command = run.plant.index("command_rr"), outside = run.plant.index("commands_outside");
  double outside_plant = 0.0, outside_control = 0.0;
  for (std::size_t i = 0; i < run.plant.rows(); ++i) outside_plant += run.plant.at(i, outside);
  for (std::size_t k = 0; k < run.control.rows(); ++k) outside_control += run.control.at(k, outside);
  EXPECT_EQ(outside_plant, outside_control);
  for (std::size_t k = 1; k < run.control.rows(); ++k) {
    // The last plant step of period k-1 ends at t_k, where the control row of period k is taken.
    const std::size_t i = k * static_cast<std::size_t>(substeps) - 1;
    ASSERT_NEAR(run.plant.at(i, time), run.control.at(k, time), 1e-12);
    ASSERT_EQ(run.plant.at(i, zs), run.control.at(k, zs));
    // Rows of a period carry that period's command.
    ASSERT_EQ(run.plant.at(i, command), run.control.at(k - 1, command));
  }
}

/// Replays a recorded command sequence, one command per control period.
class ReplayController final : public control::Controller {
 public:
  explicit ReplayController(std::vector<model::CornerVector> commands) : commands_(std::move(commands)) {}
  std::string_view name() const override { return "replay"; }
  void reset() override { k_ = 0; }
  control::DampingCommand compute(const control::ControllerInput&) noexcept override {
    control::DampingCommand c;
    c.damping = commands_[std::min(k_++, commands_.size() - 1)];
    return c;
  }

 private:
  std::vector<model::CornerVector> commands_;
  std::size_t k_ = 0;
};

/// The commands of a run's control log, one per period.
std::vector<model::CornerVector> commands_of(const metrics::ClosedLoopLog& run) {
  std::vector<model::CornerVector> commands;
  for (std::size_t k = 0; k < run.control.rows(); ++k) {
    model::CornerVector c;
    for (int i = 0; i < 4; ++i)
      c(i) = run.control.at(k, run.control.index("command_" + std::string(model::kCornerNames[i])));
    commands.push_back(c);
  }
  return commands;
}

/// The same command sequence replayed on the scenario's plant integrated at `step` [s].
metrics::ClosedLoopLog replayed(Scenario s, const std::vector<model::CornerVector>& commands, double step) {
  s.plant.step = step;
  RunOptions replay;
  replay.controller = [&](const Scenario&, const model::FullCarModel&, const model::DiscreteModel&) {
    return std::make_unique<ReplayController>(commands);
  };
  return run_closed_loop(s, "replay", replay);
}

TEST(ClosedLoopMetrics, ComfortOfASwitchingLawIsTheContinuousSignalsNotASampleAPeriod) {
  // Switching laws on a damper without lag: the heave acceleration jumps at every command, so a sample a
  // period (taken just before the next command) is biased. The same command sequence replayed on a plant
  // integrated four times finer is the independent measure of the continuous signal's RMS: the plant-rate
  // metric must agree with it, the per-period sample must not.
  Scenario s = slides();
  s.duration_s = 5.5;
  s.vehicle.damper.time_constant = 0.0;
  for (const char* law : {"skyhook", "add", "clipped-mpc", "lpv-mpc"}) {
    const metrics::ClosedLoopLog run = run_closed_loop(s, law);
    const metrics::ClosedLoopLog reference = replayed(s, commands_of(run), s.plant.step / 4.0);
    const double continuous = metrics::closed_loop_metrics(reference, s.vehicle).heave_acceleration_rms;
    const double plant_rate = metrics::closed_loop_metrics(run, s.vehicle).heave_acceleration_rms;
    const double sampled = metrics::rms(run.control.column("heave_acceleration"));
    EXPECT_NEAR(plant_rate, continuous, 0.005 * continuous) << law;
    EXPECT_LT(std::fabs(plant_rate - continuous), 0.1 * std::fabs(sampled - continuous)) << law;
  }
}

TEST(ClosedLoopMetrics, PlantRateComfortIntegratesBothSidesOfEveryJump) {
  // On a damper without lag the command jumps at the period boundary: a sample per plant step (its end, as
  // the metric used to be taken) takes one side of every jump. The metric integrates each step's square
  // from both one-sided values; against the same commands replayed at 0.1 ms its error must be far below
  // the one-sided sample's, flat and W_k weighted. Measured on the slides' bumps: integrated 0.00-0.06 %
  // from the reference, one-sided 0.5-2.0 % (sh-add -2.0 %); W_k 0.00-0.06 % against 0.8-1.5 %.
  // (With a valve's lag the 1 ms plant itself differs from the 0.1 ms one by 0.3-0.5 %: it holds the
  // lagging damping over each of its steps, a matter of the plant's step, not of the metric.) A law whose
  // commands barely jump (lpv-mpc about its reference: the one-sided sample 0.11 % off, the integrated
  // metric 0.013 %, the 1 ms plant's own difference from the 0.1 ms one) leaves too little for the
  // comparison: it is made where the one-sided sample is 0.3 % off or more (the switching laws always);
  // the metric's own accuracy is checked for every law.
  Scenario s = slides();
  s.duration_s = 5.5;
  s.vehicle.damper.time_constant = 0.0;
  for (const char* law : {"sh-add", "skyhook", "lpv-mpc", "lpv-mpc-exact"}) {
    const metrics::ClosedLoopLog run = run_closed_loop(s, law);
    const metrics::ClosedLoopMetrics m = metrics::closed_loop_metrics(run, s.vehicle);
    const metrics::ClosedLoopMetrics fine =
        metrics::closed_loop_metrics(replayed(s, commands_of(run), 1e-4), s.vehicle);
    const std::vector<double> one_side = run.plant.column("heave_acceleration");
    const double one_side_rms = metrics::rms(one_side);
    const double one_side_wk = metrics::weighted_rms(one_side, m.plant_rate_hz);
    EXPECT_NEAR(m.heave_acceleration_rms, fine.heave_acceleration_rms, 1e-3 * fine.heave_acceleration_rms)
        << law;
    EXPECT_NEAR(m.heave_acceleration_wk_rms, fine.heave_acceleration_wk_rms,
                1e-3 * fine.heave_acceleration_wk_rms)
        << law;
    EXPECT_NEAR(m.heave_acceleration_peak, fine.heave_acceleration_peak, 1e-3 * fine.heave_acceleration_peak)
        << law;
    const bool jumps =
        std::fabs(one_side_rms - fine.heave_acceleration_rms) > 3e-3 * fine.heave_acceleration_rms;
    if (std::string(law) == "sh-add" || std::string(law) == "skyhook") {
      EXPECT_TRUE(jumps) << law;
    }
    if (!jumps) continue;
    EXPECT_LT(std::fabs(m.heave_acceleration_rms - fine.heave_acceleration_rms),
              0.1 * std::fabs(one_side_rms - fine.heave_acceleration_rms))
        << law;
    EXPECT_LT(std::fabs(m.heave_acceleration_wk_rms - fine.heave_acceleration_wk_rms),
              0.1 * std::fabs(one_side_wk - fine.heave_acceleration_wk_rms))
        << law;
  }
}

}  // namespace
}  // namespace semiactive::sim
