// The observer forms its input from its own deflection-rate estimate, so its error matrix is
// A(c) - L C(c) of the model at the applied damping c. The nominal gain only guarantees c = c_nom;
// the robust design (one P for the 16 vertices of {c_min, c_max}^4) guarantees the whole range.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "observer_fixtures.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "switching_error.hpp"

namespace semiactive {
namespace {

using model::MeasurementSet;
using observer::DesignMethod;

observer::AugmentedModel augmented(MeasurementSet set, double lambda) {
  return observer::augment(model::discretise(testing::sedan(), model::kDefaultSamplingPeriod, set), lambda);
}

observer::ObserverGain design(MeasurementSet set, double mu, double radius, bool robust) {
  observer::DesignSettings s = testing::settings_for(set, DesignMethod::lmi);
  s.mu = mu;
  s.radius = radius;
  s.damping = robust ? observer::DampingDesign::robust : observer::DampingDesign::nominal;
  return observer_design::design_observer(testing::sedan(), model::kDefaultSamplingPeriod, set, s);
}

TEST(DampingVertices, AreTheModelAtTheCornerDampings) {
  const model::FullCarModel& car = testing::sedan();
  const observer::AugmentedModel m = augmented(MeasurementSet::slides, 1.0);
  const std::vector<observer::DampingVertex> v = observer::damping_vertices(m, car);
  ASSERT_EQ(v.size(), 16u);
  EXPECT_EQ(v[0].c, model::CornerVector::Constant(car.parameters().damper.c_min));
  EXPECT_EQ(v[15].c, model::CornerVector::Constant(car.parameters().damper.c_max));
  // (A(c) - A_obs) xa = B_obs ((c - c_nom) .* rho) for any state.
  observer::AugmentedVector xa = observer::AugmentedVector::LinSpaced(-0.3, 0.4);
  const model::CornerValues nominal = car.parameters().nominal_damping();
  const model::CornerVector c_nom(nominal[0], nominal[1], nominal[2], nominal[3]);
  const model::CornerVector rho =
      car.deflection_map() * xa.segment<model::kPositions>(model::state::velocity);
  const model::CornerVector u = (v[5].c - c_nom).cwiseProduct(rho);
  EXPECT_LT(((v[5].A - m.A) * xa - m.B * u).norm(), 1e-9 * (m.B * u).norm());
  EXPECT_LT(((v[5].C - m.C) * xa - m.D * u).norm(), 1e-9 * (m.D * u).norm());
}

// The diagnosis (docs/observer.md): the nominal designs leave damping vertices outside the disk (and,
// for the faster disks, outside the unit circle); the figures are printed for the record.
TEST(DampingVertices, NominalDesignIsNotGuaranteedAtTheVertices) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  struct Disk {
    double mu, radius;
  };
  for (const Disk d : {Disk{0.35, 0.6}, Disk{0.2, 0.5}, Disk{0.3, 0.4}}) {
    const observer::ObserverGain g = design(MeasurementSet::slides, d.mu, d.radius, false);
    EXPECT_FALSE(g.robust_damping());
    EXPECT_LT(g.disk_distance, d.radius);  // nominal: in the disk
    const observer::AugmentedModel m = augmented(MeasurementSet::slides, 1.0);
    const observer::VertexCheck check =
        observer::check_vertices(observer::damping_vertices(m, testing::sedan()), g, m, d.mu);
    EXPECT_NEAR(check.worst_radius, g.vertex_radius, 1e-12);
    std::cout << "nominal LMI, disk (" << d.mu << ", " << d.radius << "): worst vertex radius "
              << check.worst_radius << " at c = [" << check.worst_c.transpose() << "], max |z - mu| "
              << check.worst_disk_distance << '\n';
    EXPECT_GT(check.worst_disk_distance, d.radius) << "the nominal design happens to be robust";
  }
}

/// The robust design of slides (lambda 1) in the disk (0.35, 0.64): the default disk (0.35, 0.6) is
/// infeasible at the vertices. Made once (about 20 s of CSDP).
const observer::ObserverGain& robust_slides_gain() {
  static const observer::ObserverGain g = design(MeasurementSet::slides, 0.35, 0.64, true);
  return g;
}

TEST(DampingVertices, RobustDesignIsInfeasibleInTheDefaultDisk) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  observer::DesignSettings s = testing::settings_for(MeasurementSet::slides, DesignMethod::lmi);
  s.damping = observer::DampingDesign::robust;
  try {
    (void)observer_design::design_observer(testing::sedan(), model::kDefaultSamplingPeriod,
                                           MeasurementSet::slides, s);
    FAIL() << "the robust LMIs became feasible in the default disk: make robust_damping the default";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("infeasible"), std::string::npos) << e.what();
  }
}

TEST(DampingVertices, RobustGainKeepsEveryVertexInsideTheDisk) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  for (MeasurementSet set : {MeasurementSet::slides}) {
    const observer::ObserverGain& g = robust_slides_gain();
    ASSERT_TRUE(g.robust_damping()) << g.solver_status;
    const std::vector<observer::DampingVertex> vertices =
        observer::damping_vertices(augmented(set, g.lambda), testing::sedan());
    for (const observer::DampingVertex& v : vertices) {
      const observer::GainMatrix M = observer::filter_gain_at(g, augmented(set, g.lambda), v.c);
      for (const std::complex<double>& z : observer::filtered_error_matrix(v, M).eigenvalues()) {
        EXPECT_LT(std::abs(z - g.mu), g.radius) << to_string(set) << " c = " << v.c.transpose() << ' ' << z;
      }
    }
    EXPECT_LT(g.vertex_radius, g.mu + g.radius);
    EXPECT_LT(g.vertex_disk_distance, g.radius);
    std::cout << to_string(set) << " robust LMI: gamma " << g.gamma << ", H2 " << g.h2_norm
              << ", worst vertex radius " << g.vertex_radius << ", " << g.solver_status << '\n';
  }
}

TEST(DampingVertices, RobustGainConvergesWhileTheDampingSwitchesRandomly) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  // slides with lambda 1, three seeds (production with lambda 0.98 not yet: see docs/observer.md).
  for (MeasurementSet set : {MeasurementSet::slides}) {
    const observer::ObserverGain& g = robust_slides_gain();
    ASSERT_TRUE(g.robust_damping());
    for (unsigned seed : {1u, 2u, 3u}) {
      EXPECT_LT(testing::switching_error_ratio(g, 1200, seed), 1e-6) << to_string(set) << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace semiactive
