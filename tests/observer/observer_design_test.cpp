#include <gtest/gtest.h>

#include <complex>

#include "observer_fixtures.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/detectability.hpp"

namespace semiactive {
namespace {

using model::MeasurementSet;
using observer::DesignMethod;

observer::AugmentedModel augmented(MeasurementSet set, double lambda) {
  return observer::augment(model::discretise(testing::sedan(), model::kDefaultSamplingPeriod, set), lambda);
}

TEST(ObserverDesign, LmiSolutionSatisfiesTheLmisAndPlacesThePoles) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  for (MeasurementSet set : {MeasurementSet::slides, MeasurementSet::production}) {
    const observer::DesignSettings s = testing::settings_for(set, DesignMethod::lmi);
    const observer::AugmentedModel m = augmented(set, s.lambda);
    const observer_design::ScaledModel scaled = observer_design::scale(m, s);
    const observer_design::LmiSolution lmi = observer_design::solve_h2_lmi(scaled, s);
    EXPECT_EQ(lmi.csdp_code, 0) << lmi.status;
    // Recomputed independently of the solver's report: every block positive definite, P > 0.
    const Eigen::Vector3d eig =
        observer_design::lmi_min_eigenvalues(scaled, s.mu, s.radius, lmi.P, lmi.Y, lmi.R);
    for (int i = 0; i < 3; ++i) EXPECT_GT(eig(i), 0.0) << "block " << i;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<observer::AugmentedMatrix>(lmi.P).eigenvalues().minCoeff(), 0.0);
    EXPECT_NEAR(lmi.gamma * lmi.gamma, lmi.R.trace(), 1e-12);
    // L = P^-1 Y puts the poles of the scaled (and so of the physical) error dynamics in the disk.
    const observer::AugmentedMatrix closed = scaled.A - lmi.L_scaled * scaled.C;
    const Eigen::EigenSolver<observer::AugmentedMatrix> poles(closed, false);
    for (int i = 0; i < observer::kAugmentedStates; ++i) {
      EXPECT_LT(std::abs(poles.eigenvalues()(i) - s.mu), s.radius) << poles.eigenvalues()(i);
    }
  }
}

TEST(ObserverDesign, BothMethodsStabiliseTheErrorWithinTheH2BoundAndRoughlyAgree) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  for (MeasurementSet set : {MeasurementSet::slides, MeasurementSet::production}) {
    const observer::ObserverGain& lmi = testing::sedan_gain(set, DesignMethod::lmi);
    const observer::ObserverGain& ric = testing::sedan_gain(set, DesignMethod::riccati);
    EXPECT_EQ(ric.method, DesignMethod::riccati);
    EXPECT_EQ(lmi.method, DesignMethod::lmi);
    // The Lyapunov H2 norm, recomputed here, is within the LMI bound gamma.
    const observer::DesignSettings s = testing::settings_for(set, DesignMethod::lmi);
    const double h2 =
        observer::h2_norm(augmented(set, lmi.lambda), lmi.L, observer::noise_levels(s), s.state_scale);
    EXPECT_NEAR(h2, lmi.h2_norm, 1e-9);
    EXPECT_GT(h2, 0.0);
    EXPECT_LE(h2, lmi.gamma * (1.0 + 1e-6));
    for (const observer::ObserverGain* g : {&lmi, &ric}) {
      const observer::AugmentedModel m = augmented(set, g->lambda);
      for (const std::complex<double>& z : observer::error_poles(m, g->L)) {
        EXPECT_LT(std::abs(z - g->mu), g->radius) << to_string(g->method) << ' ' << z;
        EXPECT_LT(std::abs(z), 1.0);
      }
    }
    // The LMI minimises the H2 bound over all gains with a common Lyapunov matrix; the Riccati gain
    // is another good gain in the same disk: same order of magnitude.
    EXPECT_LT(ric.h2_norm, 5.0 * lmi.h2_norm) << to_string(set);
    EXPECT_GT(ric.h2_norm, 0.2 * lmi.h2_norm) << to_string(set);
  }
}

TEST(ObserverDesign, DiscreteLyapunovMatchesItsSeries) {
  Eigen::MatrixXd A(2, 2);
  A << 0.5, 0.2, -0.1, 0.3;
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd X = observer::solve_discrete_lyapunov(A, Q);
  Eigen::MatrixXd series = Eigen::MatrixXd::Zero(2, 2), Ak = Eigen::MatrixXd::Identity(2, 2);
  for (int k = 0; k < 200; ++k, Ak = Ak * A) series += Ak.transpose() * Q * Ak;
  EXPECT_LT((X - series).norm(), 1e-12);
}

TEST(Detectability, SlidesWithConstantRoadIsDetectable) {
  const observer::DesignSettings s;
  const observer::DetectabilityReport r = observer::check_detectability(
      augmented(MeasurementSet::slides, 1.0), s.mu, s.radius, s.state_scale, observer::noise_levels(s));
  EXPECT_TRUE(r.detectable) << r.message;
  EXPECT_GT(r.tested_eigenvalues, 0);
  EXPECT_NE(r.message.find("detectable"), std::string::npos);
}

TEST(Detectability, ProductionWithConstantRoadHasThreeUnobservableModesAtOne) {
  const observer::DesignSettings s;
  const observer::DetectabilityReport r = observer::check_detectability(
      augmented(MeasurementSet::production, 1.0), s.mu, s.radius, s.state_scale, observer::noise_levels(s));
  ASSERT_FALSE(r.detectable);
  ASSERT_EQ(r.modes.size(), 1u);
  EXPECT_NEAR(std::abs(r.modes[0].eigenvalue - 1.0), 0.0, 1e-9);
  EXPECT_EQ(r.modes[0].multiplicity, 3);  // heave, roll and pitch shifts of car and road together
  for (const char* state : {"z_s", "theta", "phi"}) {
    EXPECT_NE(r.message.find(state), std::string::npos) << r.message;
  }
}

TEST(Detectability, ProductionWithLeakyRoadIsDetectable) {
  const observer::DesignSettings s;
  for (double lambda : {0.9, 0.98, 0.995}) {
    const observer::DetectabilityReport r =
        observer::check_detectability(augmented(MeasurementSet::production, lambda), s.mu, s.radius,
                                      s.state_scale, observer::noise_levels(s));
    EXPECT_TRUE(r.detectable) << r.message;
  }
}

TEST(ObserverDesign, UndetectableConfigurationIsRefusedWithTheModes) {
  observer::DesignSettings s = testing::settings_for(MeasurementSet::production, DesignMethod::lmi);
  s.lambda = 1.0;
  try {
    (void)observer_design::design_observer(testing::sedan(), model::kDefaultSamplingPeriod,
                                           MeasurementSet::production, s);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("observer design refused"), std::string::npos) << what;
    EXPECT_NE(what.find("not detectable"), std::string::npos) << what;
    EXPECT_NE(what.find("z = 1"), std::string::npos) << what;
    EXPECT_NE(what.find("lambda < 1"), std::string::npos) << what;
  }
}

TEST(ObserverDesign, InvalidSettingsAreRejectedByName) {
  observer::DesignSettings s;
  s.radius = 0.8;  // mu 0.35 + 0.8 > 1
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s = observer::DesignSettings{};
  s.noise_accel = 0.0;
  try {
    s.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("noise_accel"), std::string::npos);
  }
  s = observer::DesignSettings{};
  s.lambda = 1.2;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive
