// The time-varying Kalman filter of the augmented model: its steady state at constant damping is the
// Riccati design's, it converges under arbitrary switching of the damping, its covariance matches the
// actual error on the linear model it assumes, and its update is real-time safe.
#include "semiactive/observer/kalman_observer.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "../support/allocation_counter.hpp"
#include "observer_fixtures.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/gain_schedule.hpp"
#include "semiactive/observer_design/observer_design.hpp"

namespace semiactive {
namespace {

using model::MeasurementSet;
using ::testing::HasSubstr;

/// Process noise q I in the scaled coordinates, the Riccati design's assumption.
observer::KalmanSettings uniform_noise_settings(double q) {
  observer::KalmanSettings s;
  s.state_noise = std::sqrt(q);
  s.road_noise = std::sqrt(q) * s.state_scale(model::kStates);  // road scale 0.01 m
  return s;
}

/// A damping command switching at random between c_min and c_max at every corner independently.
struct SwitchingDamping {
  explicit SwitchingDamping(unsigned seed) : rng(seed) {}
  model::CornerVector next(const observer::DampingBox& box) {
    model::CornerVector c;
    for (int i = 0; i < model::kCorners; ++i) c(i) = high(rng) ? box.c_max : box.c_min;
    return c;
  }
  std::mt19937 rng;
  std::bernoulli_distribution high{0.5};
};

TEST(KalmanObserver, AtConstantNominalDampingConvergesToTheRiccatiDesign) {
  // With Q = q I and R = I in the scaled coordinates and c = c_nom throughout, the filter's prior
  // covariance is the Riccati recursion, whose limit is the stabilising solution of the filter DARE that
  // riccati_design.cpp solves by doubling (disk centre 0, radius 1: the plain Kalman predictor). The
  // predictor gain is A_obs times the filter gain.
  for (const double q : {1e-5, 1e-2}) {
    const observer::KalmanSettings settings = uniform_noise_settings(q);
    observer::KalmanObserver kf(testing::sedan(), model::kDefaultSamplingPeriod, MeasurementSet::slides,
                                settings);
    const model::CornerVector c_nom = observer::damping_box(testing::sedan()).c_nom;
    const model::MeasurementVector y = model::MeasurementVector::Zero();
    for (int k = 0; k < 20000; ++k) kf.update(y, c_nom);

    observer::DesignSettings design =
        testing::settings_for(MeasurementSet::slides, observer::DesignMethod::riccati);
    const observer_design::ScaledModel scaled = observer_design::scale(kf.model(), design);
    const observer::GainMatrix L_s = observer_design::solve_riccati_gain(scaled, 0.0, 1.0, q);
    const observer::GainMatrix L = scaled.T.asDiagonal() * L_s * scaled.F.cwiseInverse().asDiagonal();
    const observer::GainMatrix L_kalman = kf.model().A * kf.filter_gain();
    EXPECT_LT((L_kalman - L).norm(), 1e-7 * L.norm()) << "q " << q;

    // The prior covariance solves the DARE X = A X A' - A X C' (C X C' + I)^-1 C X A' + q I.
    const observer::AugmentedMatrix& X = kf.scaled_prior_covariance();
    const Eigen::Matrix<double, 8, 8> S =
        scaled.C * X * scaled.C.transpose() + Eigen::Matrix<double, 8, 8>::Identity();
    const observer::AugmentedMatrix residual =
        scaled.A * X * scaled.A.transpose() -
        scaled.A * X * scaled.C.transpose() * S.ldlt().solve(scaled.C * X * scaled.A.transpose()) +
        q * observer::AugmentedMatrix::Identity() - X;
    EXPECT_LT(residual.norm(), 1e-9 * X.norm()) << "q " << q;
    EXPECT_LT((X - X.transpose()).norm(), 1e-14 * X.norm());
  }
}

TEST(KalmanObserver, ErrorConvergesWithoutNoiseWhileTheDampingSwitchesEveryStep) {
  // The LPV plant xa+ = A(c) xa, y = C(c) xa with every corner's damping switching at random between
  // c_min and c_max every step (the case the fast nominal LMI gains fail), from a wrong initial state.
  const model::FullCarModel& car = testing::sedan();
  const observer::DampingBox box = observer::damping_box(car);
  for (const unsigned seed : {1u, 2u, 3u}) {
    observer::KalmanObserver kf(car, model::kDefaultSamplingPeriod, MeasurementSet::slides,
                                observer::KalmanSettings{});
    const observer::AugmentedModel& m = kf.model();
    const observer::AugmentedVector& T = kf.settings().state_scale;
    observer::AugmentedVector xa = observer::AugmentedVector::Zero();
    xa(0) = 0.01;
    xa(1) = -0.004;
    xa(2) = 0.003;
    xa(8) = 0.05;
    xa(10) = 0.3;
    xa.tail<4>() << 0.02, 0.01, -0.01, 0.015;
    kf.reset(model::StateVector::Zero(), model::CornerVector::Zero());
    const double e0 = (kf.augmented_state() - xa).cwiseQuotient(T).norm();
    SwitchingDamping damping(seed);
    model::CornerVector c = box.c_nom;
    double e = e0;
    for (int k = 0; k < 2000; ++k) {
      kf.update(observer::damping_model(m, car, c).C * xa, c);
      ASSERT_TRUE(kf.last_update_ok());
      e = (kf.augmented_state() - xa).cwiseQuotient(T).norm();
      c = damping.next(box);
      xa = observer::damping_model(m, car, c).A * xa;
    }
    EXPECT_LT(e / e0, 1e-6) << "seed " << seed;
    // The covariance stays bounded and positive definite under the switching.
    const Eigen::SelfAdjointEigenSolver<observer::AugmentedMatrix> eig(kf.scaled_covariance());
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    EXPECT_LT(eig.eigenvalues().maxCoeff(), 1.0);
  }
}

TEST(KalmanObserver, CovarianceMatchesTheErrorOnTheLinearModelItAssumes) {
  // A noisy simulation of the filter's own model (process noise Q, sensor noise R, damping switching at
  // random every step): the normalised estimation error squared e' P^-1 e has mean 18 (the number of
  // states) when P is the error's covariance. Averaged over 3 runs of 3000 steps after 200 of transient.
  const model::FullCarModel& car = testing::sedan();
  const observer::DampingBox box = observer::damping_box(car);
  observer::KalmanSettings settings;
  settings.road_noise = 1e-3;
  settings.state_noise = 1e-2;
  settings.force_noise = 200.0;
  double nees_sum = 0.0;
  long samples = 0;
  for (const unsigned seed : {11u, 12u, 13u}) {
    observer::KalmanObserver kf(car, model::kDefaultSamplingPeriod, MeasurementSet::slides, settings);
    const observer::AugmentedModel& m = kf.model();
    const observer::AugmentedVector T = settings.state_scale;
    // xa+ = A(c) xa + T Q^1/2 n (Q in scaled units, with the force noise not diagonal).
    const observer::AugmentedMatrix process_root =
        T.asDiagonal() * observer::AugmentedMatrix(kf.scaled_process_noise().llt().matrixL());
    const observer::OutputVector sensor_sigma = observer::noise_levels(settings);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const auto gaussian = [&](auto& v) {
      for (int i = 0; i < v.size(); ++i) v(i) = normal(rng);
    };
    // The truth starts from the filter's prior: x ~ N(0, P0).
    observer::AugmentedVector xa;
    gaussian(xa);
    xa = xa.cwiseProduct(settings.initial_spread * T);
    kf.reset(model::StateVector::Zero(), model::CornerVector::Zero());
    SwitchingDamping damping(seed);
    model::CornerVector c = box.c_nom;
    for (int k = 0; k < 3200; ++k) {
      observer::OutputVector nu;
      gaussian(nu);
      kf.update(observer::damping_model(m, car, c).C * xa + sensor_sigma.cwiseProduct(nu), c);
      if (k >= 200) {
        const observer::AugmentedVector e = (kf.augmented_state() - xa).cwiseQuotient(T);
        nees_sum += e.dot(kf.scaled_covariance().ldlt().solve(e));
        ++samples;
      }
      c = damping.next(box);
      observer::AugmentedVector w;
      gaussian(w);
      xa = observer::damping_model(m, car, c).A * xa + process_root * w;
    }
  }
  const double nees = nees_sum / static_cast<double>(samples);
  EXPECT_NEAR(nees, 18.0, 1.5) << "mean NEES over " << samples << " samples";
}

TEST(KalmanObserver, UpdateDoesNotAllocate) {
  observer::KalmanObserver kf(testing::sedan(), model::kDefaultSamplingPeriod, MeasurementSet::slides,
                              observer::KalmanSettings{});
  kf.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  model::MeasurementVector y = model::MeasurementVector::Constant(0.001);
  model::CornerVector c = model::CornerVector::Constant(2000.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double sink = 0.0;
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    y(k % 8) += 1e-4;
    c(k % 4) = k % 3 == 0 ? 300.0 : 4000.0;
    if (k == 500) {
      kf.update(model::MeasurementVector::Constant(nan), c);  // the skipped-correction path
      kf.update(y, model::CornerVector::Constant(nan));       // the nominal-damping path
    }
    kf.update(y, c);
    sink += kf.state()(0) + kf.road()(1);
  }
  kf.reset(model::StateVector::Zero(), model::CornerVector::Zero());
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(KalmanObserver, NonFiniteMeasurementSkipsTheCorrectionAndNonFiniteDampingIsNominal) {
  const model::FullCarModel& car = testing::sedan();
  const model::CornerVector c_nom = observer::damping_box(car).c_nom;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  observer::KalmanObserver kf(car, model::kDefaultSamplingPeriod, MeasurementSet::slides,
                              observer::KalmanSettings{});
  const model::MeasurementVector y = model::MeasurementVector::Constant(1e-3);
  for (int k = 0; k < 50; ++k) kf.update(y, c_nom);
  const observer::AugmentedVector before = kf.augmented_state();
  const observer::AugmentedMatrix P_before = kf.scaled_covariance();

  model::MeasurementVector bad = y;
  bad(3) = nan;
  kf.update(bad, c_nom);
  EXPECT_FALSE(kf.last_update_ok());
  EXPECT_EQ(kf.skipped_corrections(), 1);
  EXPECT_TRUE(kf.augmented_state().isApprox(kf.model().A * before, 1e-12));  // the prediction
  EXPECT_EQ(kf.scaled_covariance(), kf.scaled_prior_covariance());
  EXPECT_GT(kf.scaled_covariance().trace(), P_before.trace());  // uncertainty grows without a measurement

  // A non-finite damping: the step runs at c_nom (the same result as with c_nom given), flagged.
  observer::KalmanObserver a = kf, b = kf;
  model::CornerVector c = c_nom;
  c(1) = nan;
  a.update(y, c);
  b.update(y, c_nom);
  EXPECT_FALSE(a.last_update_ok());
  EXPECT_TRUE(b.last_update_ok());
  EXPECT_EQ(a.augmented_state(), b.augmented_state());
  EXPECT_TRUE(a.augmented_state().allFinite());
}

TEST(KalmanObserver, RejectsBadSettingsAndAnUndetectableConfiguration) {
  const auto error = [](const observer::KalmanSettings& s, MeasurementSet set) -> std::string {
    try {
      observer::KalmanObserver kf(testing::sedan(), model::kDefaultSamplingPeriod, set, s);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  const auto with = [](auto change) {
    observer::KalmanSettings s;
    change(s);
    return s;
  };
  EXPECT_THAT(error(with([](auto& s) { s.road_noise = 0.0; }), MeasurementSet::slides),
              HasSubstr("road_noise must be > 0"));
  EXPECT_THAT(error(with([](auto& s) { s.state_noise = -1e-3; }), MeasurementSet::slides),
              HasSubstr("state_noise must be >= 0"));
  EXPECT_THAT(error(with([](auto& s) { s.force_noise = -1.0; }), MeasurementSet::slides),
              HasSubstr("force_noise must be >= 0"));
  EXPECT_THAT(error(with([](auto& s) { s.lambda = 1.2; }), MeasurementSet::slides), HasSubstr("lambda"));
  EXPECT_THAT(error(with([](auto& s) { s.noise_accel = std::nan(""); }), MeasurementSet::slides),
              HasSubstr("noise_accel"));
  EXPECT_THAT(error(with([](auto& s) { s.initial_spread = 0.0; }), MeasurementSet::slides),
              HasSubstr("initial_spread"));
  // Accelerations and deflections with a constant road: the covariance of the unobservable common
  // shift would grow without bound.
  EXPECT_THAT(error(observer::KalmanSettings{}, MeasurementSet::production), HasSubstr("not detectable"));
  EXPECT_EQ(error(with([](auto& s) { s.lambda = 0.98; }), MeasurementSet::production), "no error");
}

}  // namespace
}  // namespace semiactive
