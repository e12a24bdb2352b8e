// The gain-scheduled observer: M(c) interpolated in the known damping command, one Lyapunov matrix P
// for the disk LMIs at the 16 damping vertices. Checked here independently of the design code: the LMI
// residuals at every vertex, the error matrix at the vertices and at random interior points, the
// estimate converging while the damping switches at random every step (where the nominal gain fails),
// and the interpolation weights.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "observer_fixtures.hpp"
#include "semiactive/observer/design_analysis.hpp"
#include "semiactive/observer/extended_observer.hpp"
#include "semiactive/observer/gain_schedule.hpp"
#include "switching_error.hpp"

namespace semiactive {
namespace {

using model::MeasurementSet;

observer::AugmentedModel augmented(MeasurementSet set, double lambda) {
  return observer::augment(model::discretise(testing::sedan(), model::kDefaultSamplingPeriod, set), lambda);
}

TEST(GainSchedule, MultilinearWeightsArePositiveSumToOneAndPickTheVertices) {
  const observer::DampingBox box = observer::damping_box(testing::sedan());
  observer::ScheduleWeights w;
  for (int i = 0; i < 16; ++i) {
    observer::schedule_weights(observer::ScheduleKind::multilinear, box, observer::box_vertex(box, i), w);
    for (int g = 0; g < 16; ++g) EXPECT_DOUBLE_EQ(w(g), g == i ? 1.0 : 0.0) << "vertex " << i;
  }
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> c(box.c_min, box.c_max);
  for (int k = 0; k < 100; ++k) {
    const model::CornerVector point(c(rng), c(rng), c(rng), c(rng));
    observer::schedule_weights(observer::ScheduleKind::multilinear, box, point, w);
    EXPECT_NEAR(w.sum(), 1.0, 1e-14);
    EXPECT_GE(w.minCoeff(), 0.0);
    // The weights reproduce c itself (an affine function is interpolated exactly).
    model::CornerVector back = model::CornerVector::Zero();
    for (int i = 0; i < 16; ++i) back += w(i) * observer::box_vertex(box, i);
    EXPECT_LT((back - point).norm(), 1e-9);
  }
}

TEST(GainSchedule, AffineWeightsAreTheNormalisedDampingOffsets) {
  const observer::DampingBox box = observer::damping_box(testing::sedan());
  observer::ScheduleWeights w;
  observer::schedule_weights(observer::ScheduleKind::affine, box, box.c_nom, w);
  EXPECT_DOUBLE_EQ(w(0), 1.0);
  EXPECT_DOUBLE_EQ(w.tail<15>().cwiseAbs().sum(), 0.0);
  const model::CornerVector c(box.c_min, box.c_max, 1000.0, 2500.0);
  observer::schedule_weights(observer::ScheduleKind::affine, box, c, w);
  for (int j = 0; j < 4; ++j) EXPECT_DOUBLE_EQ(w(1 + j), (c(j) - box.c_nom(j)) / (box.c_max - box.c_min));
  // Outside the box the command is clamped; a non-finite command is c_nom.
  observer::schedule_weights(observer::ScheduleKind::affine, box, model::CornerVector::Constant(1e6), w);
  for (int j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(w(1 + j), (box.c_max - box.c_nom(j)) / (box.c_max - box.c_min));
  observer::schedule_weights(observer::ScheduleKind::affine, box, model::CornerVector::Constant(std::nan("")),
                             w);
  EXPECT_DOUBLE_EQ(w.tail<4>().cwiseAbs().sum(), 0.0);
}

// The SDP's solution satisfies every LMI block at every vertex, recomputed here from P, Y_g, R.
TEST(GainSchedule, LmiResidualsArePositiveAtEveryVertex) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  const MeasurementSet set = MeasurementSet::slides;
  const observer::DesignSettings s = testing::scheduled_settings(set);
  const observer::AugmentedModel m = augmented(set, s.lambda);
  const std::vector<observer::DampingVertex> vertices = observer::damping_vertices(m, testing::sedan());
  const observer_design::ScaledModel scaled =
      observer_design::scale_filtered(m, testing::sedan(), vertices, s);
  const observer_design::LmiSolution lmi = observer_design::solve_h2_lmi(scaled, s);
  ASSERT_TRUE(lmi.csdp_code == 0 || lmi.csdp_code == 3) << lmi.status;
  ASSERT_EQ(lmi.Y_gains.size(), 5u);
  constexpr int n = observer::kAugmentedStates;
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<observer::AugmentedMatrix>(lmi.P).eigenvalues().minCoeff(), 0.0);
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    // Y(i) = sum_g w_g(c_i) Y_g with the affine weights of vertex i, written out here.
    const observer::DampingBox box = observer::damping_box(testing::sedan());
    observer::GainMatrix Y = lmi.Y_gains[0];
    for (int j = 0; j < 4; ++j)
      Y += (vertices[i].c(j) - box.c_nom(j)) / (box.c_max - box.c_min) * lmi.Y_gains[1 + j];
    const observer::AugmentedMatrix A = scaled.A_vertices[i];
    const observer::AugmentedOutputMatrix Ct =
        scaled.F.cwiseInverse().asDiagonal() * vertices[i].C * vertices[i].A * scaled.T.asDiagonal();
    const observer::AugmentedMatrix Nd = (lmi.P * A - Y * Ct - s.mu * lmi.P) / s.radius;
    Eigen::MatrixXd disk(2 * n, 2 * n);
    disk << lmi.P, Nd.transpose(), Nd, lmi.P;
    const double e = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(disk).eigenvalues().minCoeff();
    EXPECT_GT(e, 0.0) << "disk LMI at vertex " << i;
    worst = std::min(worst, e);
  }
  const Eigen::Vector3d eig =
      observer_design::lmi_min_eigenvalues(scaled, s.mu, s.radius, lmi.P, lmi.Y_gains, lmi.R);
  for (int k = 0; k < 3; ++k) EXPECT_GT(eig(k), 0.0) << "block kind " << k;
  EXPECT_NEAR(worst, eig(0), 1e-6 * std::max(1.0, std::abs(eig(0))));
  std::cout << "scheduled LMI: " << lmi.variables << " variables, " << lmi.blocks << " blocks, gamma "
            << lmi.gamma << ", min eigenvalues (disk, H2, R) " << eig.transpose() << ", CSDP " << lmi.seconds
            << " s\n";
}

TEST(GainSchedule, ShippedScheduledGainsHaveTheScheduledSettings) {
  for (MeasurementSet set : {MeasurementSet::slides, MeasurementSet::production}) {
    const observer::ObserverGain& g = testing::scheduled_gain(set);
    const observer::DesignSettings s = testing::scheduled_settings(set);
    EXPECT_EQ(g.set, set);
    EXPECT_EQ(g.damping, observer::DampingDesign::scheduled) << g.solver_status;
    EXPECT_EQ(g.schedule, s.schedule);
    EXPECT_EQ(g.method, observer::DesignMethod::lmi) << g.solver_status;
    EXPECT_EQ(g.filter_gains.size(), 5u);
    EXPECT_DOUBLE_EQ(g.lambda, s.lambda);
    EXPECT_DOUBLE_EQ(g.mu, s.mu);
    EXPECT_DOUBLE_EQ(g.radius, s.radius);
    EXPECT_DOUBLE_EQ(g.noise_accel, s.noise_accel);
    EXPECT_DOUBLE_EQ(g.noise_position, s.noise_position);
    EXPECT_LT(g.vertex_disk_distance, g.radius);
  }
}

TEST(GainSchedule, ErrorMatrixInsideTheDiskAtTheVerticesAndAtRandomInteriorPoints) {
  for (MeasurementSet set : {MeasurementSet::slides, MeasurementSet::production}) {
    const observer::ObserverGain& g = testing::scheduled_gain(set);
    ASSERT_EQ(g.damping, observer::DampingDesign::scheduled) << g.solver_status;
    const observer::AugmentedModel m = augmented(set, g.lambda);
    std::vector<observer::DampingVertex> points = observer::damping_vertices(m, testing::sedan());
    const std::size_t vertex_count = points.size();
    for (const observer::DampingVertex& v : observer::sample_damping_box(m, testing::sedan(), 500, 99))
      points.push_back(v);
    observer::ExtendedObserver obs(testing::sedan(), g);
    double worst_vertex = 0.0, worst_sample = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      // The observer's own gain at c, and the predictor form A(c) - L(c) C(c), L(c) = A(c) M(c).
      const observer::GainMatrix M = obs.filter_gain(points[i].c);
      const observer::AugmentedMatrix predictor = points[i].A - points[i].A * M * points[i].C;
      double distance = 0.0;
      for (const std::complex<double>& z : predictor.eigenvalues())
        distance = std::max(distance, std::abs(z - g.mu));
      if (i < vertex_count) {
        worst_vertex = std::max(worst_vertex, distance);
        EXPECT_LT(distance, g.radius) << to_string(set) << " vertex " << i;
      } else {
        worst_sample = std::max(worst_sample, distance);
      }
    }
    EXPECT_LT(worst_sample, g.radius) << to_string(set) << ": an interior point leaves the disk";
    std::cout << to_string(set) << " scheduled: max |z - mu| at the vertices " << worst_vertex
              << ", at 500 interior points " << worst_sample << " (radius " << g.radius << "), vertex radius "
              << g.vertex_radius << ", gamma " << g.gamma << ", " << g.solver_status << '\n';
  }
}

TEST(GainSchedule, EstimateConvergesWhileTheDampingSwitchesRandomlyEveryStep) {
  // One Lyapunov matrix for the disk at every vertex: ||e||_P shrinks at least by mu + radius = 0.99 per
  // step whatever the switching between the vertices; 2000 steps take the error below 1e-6.
  for (MeasurementSet set : {MeasurementSet::slides, MeasurementSet::production}) {
    const observer::ObserverGain& g = testing::scheduled_gain(set);
    for (unsigned seed : {1u, 2u, 3u}) {
      const double r = testing::switching_error_ratio(g, 2000, seed);
      EXPECT_LT(r, 1e-6) << to_string(set) << " seed " << seed;
      std::cout << to_string(set) << " scheduled, seed " << seed << ": error ratio after 2000 steps " << r
                << '\n';
    }
  }
}

TEST(GainSchedule, TheSwitchingTestFailsForANominalGain) {
  if (!observer_design::lmi_design_available()) GTEST_SKIP() << testing::kWithoutCsdp;
  // The same test must be able to fail: the nominal design in the faster disk (0.2, 0.5), whose error
  // matrix is unstable at the c_max vertex (spectral radius 2.86), diverges. (The default nominal gain
  // passes it, see the next test: its worst vertex radius is 0.98 < 1; the divergence seen in closed
  // loop came from the faster disks.)
  observer::DesignSettings s = testing::settings_for(MeasurementSet::slides, observer::DesignMethod::lmi);
  s.mu = 0.2;
  s.radius = 0.5;
  const observer::ObserverGain fast = observer_design::design_observer(
      testing::sedan(), model::kDefaultSamplingPeriod, MeasurementSet::slides, s);
  ASSERT_EQ(fast.damping, observer::DampingDesign::nominal);
  ASSERT_LT(fast.disk_distance, 0.5);  // a good gain at c_nom ...
  EXPECT_GT(fast.vertex_radius, 1.0);  // ... unstable at a damping vertex
  std::cout << "nominal (0.2, 0.5): worst vertex radius " << fast.vertex_radius << '\n';
  for (unsigned seed : {1u, 2u, 3u}) {
    const double r = testing::switching_error_ratio(fast, 2000, seed);
    EXPECT_GT(r, 1.0) << "seed " << seed << ": the nominal (0.2, 0.5) gain passes the switching test";
    std::cout << "nominal (0.2, 0.5), seed " << seed << ": error ratio " << r << '\n';
  }
}

TEST(GainSchedule, TheShippedDefaultNominalGainsConvergeWhileTheDampingSwitches) {
  // The default (nominal, disk 0.35/0.6) carries no switching guarantee, but every vertex of its error
  // matrix is Schur stable (worst spectral radius 0.981) and under the same random switching it converges.
  for (const char* file : {"sedan_slides_lambda1.json", "sedan_production_lambda098.json"}) {
    const observer::ObserverGain g = observer_design::load_gain(io::data_directory() / "observers" / file);
    ASSERT_EQ(g.damping, observer::DampingDesign::nominal) << file;
    EXPECT_LT(g.vertex_radius, 1.0) << file;
    for (unsigned seed : {1u, 2u, 3u}) {
      const double r = testing::switching_error_ratio(g, 2000, seed);
      EXPECT_LT(r, 1e-6) << file << " seed " << seed;
      std::cout << file << " (nominal 0.35/0.6, vertex radius " << g.vertex_radius << "), seed " << seed
                << ": error ratio after 2000 steps " << r << '\n';
    }
  }
}

}  // namespace
}  // namespace semiactive
