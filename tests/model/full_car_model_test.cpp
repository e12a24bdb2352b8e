#include "semiactive/model/full_car_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <functional>

#include "sedan.hpp"

namespace semiactive::model {
namespace {

using testing::sedan_parameters;

// --- An independent derivation: energy functions written with scalar corner formulas, differentiated
// numerically. V and D are quadratic, so central differences with a unit step are exact up to rounding.
struct Scalars {
  double ms, Ix, Iy, lf, lr, tf, tr;
  double mus[4], k[4], c[4], kt[4];
};

Scalars scalars(const VehicleParameters& p) {
  Scalars s{p.sprung_mass, p.roll_inertia, p.pitch_inertia, p.lf, p.lr, p.tf, p.tr, {}, {}, {}, {}};
  for (int i = 0; i < 4; ++i) {
    const AxleParameters& a = i < 2 ? p.front : p.rear;
    s.mus[i] = a.unsprung_mass;
    s.k[i] = a.spring_stiffness;
    s.c[i] = a.nominal_damping;
    s.kt[i] = a.tyre_stiffness;
  }
  return s;
}

// Suspension deflections from the corner heights of the slides (z_s, theta = roll, phi = pitch).
std::array<double, 4> deflections(const Scalars& s, const Eigen::VectorXd& q) {
  const double zs = q(0), theta = q(1), phi = q(2);
  return {zs - s.lf * phi + s.tf * theta - q(3), zs - s.lf * phi - s.tf * theta - q(4),
          zs + s.lr * phi + s.tr * theta - q(5), zs + s.lr * phi - s.tr * theta - q(6)};
}

// Potential energy of springs and tyres; q (7) then the road w (4) in one vector of 11.
double potential(const Scalars& s, const Eigen::VectorXd& qw) {
  const auto d = deflections(s, qw.head(7));
  double v = 0.0;
  for (int i = 0; i < 4; ++i)
    v += 0.5 * s.k[i] * d[i] * d[i] + 0.5 * s.kt[i] * std::pow(qw(3 + i) - qw(7 + i), 2);
  return v;
}

double rayleigh(const Scalars& s, const Eigen::VectorXd& qdot) {
  const auto d = deflections(s, qdot);
  double r = 0.0;
  for (int i = 0; i < 4; ++i) r += 0.5 * s.c[i] * d[i] * d[i];
  return r;
}

Eigen::MatrixXd hessian(const std::function<double(const Eigen::VectorXd&)>& f, int n) {
  Eigen::MatrixXd h(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
      auto at = [&](double a, double b) {
        Eigen::VectorXd y = x;
        y(i) += a;
        y(j) += b;
        return f(y);
      };
      h(i, j) = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / 4.0;
    }
  }
  return h;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

TEST(FullCarModel, MatricesAgreeWithAnEnergyDerivation) {
  const VehicleParameters p = sedan_parameters();
  const FullCarModel car(p);
  const Scalars s = scalars(p);

  const Eigen::MatrixXd h = hessian([&](const Eigen::VectorXd& qw) { return potential(s, qw); }, 11);
  const Eigen::MatrixXd stiffness = h.topLeftCorner(7, 7);
  const Eigen::MatrixXd road_coupling = -h.topRightCorner(7, 4);  // generalised force per road height
  const Eigen::MatrixXd damping = hessian([&](const Eigen::VectorXd& v) { return rayleigh(s, v); }, 7);
  // Virtual work of the damper force u (pulls the body down when extended): Q = -(d z_def / d q)' u.
  Eigen::MatrixXd damper_force(7, 4);
  for (int i = 0; i < 7; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(7);
    e(i) = 1.0;
    const auto d = deflections(s, e);
    for (int c = 0; c < 4; ++c) damper_force(i, c) = -d[c];
  }
  Eigen::VectorXd mass(7);
  mass << s.ms, s.Ix, s.Iy, s.mus[0], s.mus[1], s.mus[2], s.mus[3];
  const Eigen::MatrixXd mass_inverse = mass.cwiseInverse().asDiagonal();

  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(14, 14);
  a.topRightCorner(7, 7).setIdentity();
  a.bottomLeftCorner(7, 7) = -mass_inverse * stiffness;
  a.bottomRightCorner(7, 7) = -mass_inverse * damping;
  Eigen::MatrixXd b1 = Eigen::MatrixXd::Zero(14, 4), b2 = Eigen::MatrixXd::Zero(14, 4);
  b1.bottomRows(7) = mass_inverse * road_coupling;
  b2.bottomRows(7) = mass_inverse * damper_force;

  EXPECT_LT(relative_error(car.stiffness_matrix(), stiffness), 1e-12);
  EXPECT_LT(relative_error(car.damping_matrix(), damping), 1e-12);
  EXPECT_LT(relative_error(car.A(), a), 1e-9);
  EXPECT_LT(relative_error(car.B1(), b1), 1e-9);
  EXPECT_LT(relative_error(car.B2(), b2), 1e-9);
}

TEST(FullCarModel, StiffnessAndDampingAreSymmetricPositive) {
  const FullCarModel car(sedan_parameters());
  const PositionMatrix& k = car.stiffness_matrix();
  const PositionMatrix& c = car.damping_matrix();
  EXPECT_LT((k - k.transpose()).cwiseAbs().maxCoeff(), 1e-9 * k.cwiseAbs().maxCoeff());
  EXPECT_LT((c - c.transpose()).cwiseAbs().maxCoeff(), 1e-9 * c.cwiseAbs().maxCoeff());
  // The tyres hold the car to the ground: K is positive definite.
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<PositionMatrix>(k).eigenvalues().minCoeff(), 0.0);
  // Four dampers damp seven coordinates: C is positive semidefinite of rank 4.
  const auto c_eigen = Eigen::SelfAdjointEigenSolver<PositionMatrix>(c).eigenvalues();
  EXPECT_GT(c_eigen.minCoeff(), -1e-9 * c_eigen.maxCoeff());
  EXPECT_EQ((c_eigen.array() > 1e-9 * c_eigen.maxCoeff()).count(), 4);
}

TEST(FullCarModel, PassiveCarIsAsymptoticallyStable) {
  const FullCarModel car(sedan_parameters());
  const auto eigenvalues = car.A().eigenvalues();
  for (int i = 0; i < kStates; ++i) EXPECT_LT(eigenvalues(i).real(), -0.1) << "eigenvalue " << eigenvalues(i);
}

TEST(FullCarModel, StaticDeflectionsUnderGravityMatchTheHandComputation) {
  const VehicleParameters p = sedan_parameters();
  const FullCarModel car(p);
  constexpr double g = 9.81;
  Eigen::Matrix<double, 7, 1> weight;
  weight << -p.sprung_mass * g, 0.0, 0.0, -p.front.unsprung_mass * g, -p.front.unsprung_mass * g,
      -p.rear.unsprung_mass * g, -p.rear.unsprung_mass * g;
  const Eigen::Matrix<double, 7, 1> q = car.stiffness_matrix().ldlt().solve(weight);
  const CornerVector deflection = car.deflection_map() * q;
  // Lever rule: each front spring carries ms g lr / (2 L), each rear one ms g lf / (2 L).
  const double front_spring_load = p.sprung_mass * g * p.lr / p.wheelbase() / 2.0;
  const double rear_spring_load = p.sprung_mass * g * p.lf / p.wheelbase() / 2.0;
  const double expected_spring[4] = {
      front_spring_load / p.front.spring_stiffness, front_spring_load / p.front.spring_stiffness,
      rear_spring_load / p.rear.spring_stiffness, rear_spring_load / p.rear.spring_stiffness};
  const CornerValues tyre_load = p.static_tyre_load(g);
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(-deflection(c), expected_spring[c], 1e-9) << kCornerNames[c];
    EXPECT_NEAR(-q(3 + c), tyre_load[c] / p.axle(c).tyre_stiffness, 1e-9) << kCornerNames[c];
  }
  EXPECT_NEAR(q(state::roll), 0.0, 1e-12);  // symmetric car: no static roll
}

// Steady state of the continuous model for a constant road w: A x + B1 w = 0.
StateVector steady_state(const FullCarModel& car, const CornerVector& w) {
  return car.A().partialPivLu().solve(-car.B1() * w);
}

TEST(FullCarModel, RoadEqualOnLeftAndRightGivesNoRoll) {
  const FullCarModel car(sedan_parameters());
  // Roll row of the road input is zero for a left/right-symmetric road, transient and steady alike.
  const CornerVector symmetric(0.03, 0.03, -0.01, -0.01);
  EXPECT_NEAR((car.B1() * symmetric)(state::velocity + state::roll), 0.0, 1e-12);
  EXPECT_NEAR(steady_state(car, symmetric)(state::roll), 0.0, 1e-12);
  EXPECT_NEAR((car.A() * StateVector::Unit(state::heave))(state::velocity + state::roll), 0.0, 1e-12);
}

TEST(FullCarModel, FrontBumpGivesPitchAndLeftBumpGivesRoll) {
  const FullCarModel car(sedan_parameters());
  const StateVector front = steady_state(car, CornerVector(0.05, 0.05, 0.0, 0.0));
  // Front raised: nose up. phi is positive when the rear corners rise (z_s_rl = z_s + lr phi), so the
  // nose-up attitude is phi < 0.
  EXPECT_LT(front(state::pitch), -1e-3);
  EXPECT_NEAR(front(state::roll), 0.0, 1e-12);
  const StateVector left = steady_state(car, CornerVector(0.05, 0.0, 0.05, 0.0));
  // Left raised: theta > 0 raises the left corners (z_s_fl = z_s + tf theta).
  EXPECT_GT(left(state::roll), 1e-3);
  // Rigid road step: the car rises with the road, corners end at the road height.
  const StateVector all = steady_state(car, CornerVector::Constant(0.05));
  EXPECT_NEAR(all(state::heave), 0.05, 1e-12);
  EXPECT_NEAR(car.deflection(all).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(FullCarModel, MeasurementMapsAreConsistentWithTheStateDerivative) {
  const FullCarModel car(sedan_parameters());
  StateVector x = StateVector::LinSpaced(0.01, 0.14);
  const CornerVector w(0.01, -0.02, 0.005, 0.0), u(100.0, -50.0, 20.0, 0.0);
  const StateVector xdot = car.A() * x + car.B1() * w + car.B2() * u;
  const CornerVector corner_acceleration = car.corner_map() * xdot.segment<3>(state::velocity);
  for (MeasurementSet set : {MeasurementSet::slides, MeasurementSet::production}) {
    const MeasurementMap m = car.measurements(set);
    const MeasurementVector y = m.C * x + m.D1 * w + m.D2 * u;
    EXPECT_LT((y.head<4>() - corner_acceleration).cwiseAbs().maxCoeff(), 1e-9);
    const CornerVector second =
        set == MeasurementSet::slides ? CornerVector(x.segment<4>(3)) : car.deflection(x);
    EXPECT_LT((y.tail<4>() - second).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(m.names.size(), 8u);
  }
  EXPECT_THROW(parse_measurement_set("lidar"), std::invalid_argument);
}

TEST(FullCarModel, PerformanceOutputsHaveTheirPhysicalMeaning) {
  const VehicleParameters p = sedan_parameters();
  const FullCarModel car(p);
  const OutputMap z = car.performance_outputs();
  StateVector x = StateVector::LinSpaced(-0.05, 0.08);
  const CornerVector w(0.01, -0.02, 0.005, 0.0), u(10.0, -5.0, 2.0, 1.0);
  const Eigen::VectorXd out = z.C * x + z.D1 * w + z.D2 * u;
  const StateVector xdot = car.A() * x + car.B1() * w + car.B2() * u;
  EXPECT_NEAR(out(z.row("heave_acceleration")), xdot(state::velocity), 1e-9);
  EXPECT_NEAR(out(z.row("roll")), x(state::roll), 1e-15);
  EXPECT_NEAR(out(z.row("deflection_rate_rr")), car.deflection_rate(x)(3), 1e-15);
  EXPECT_NEAR(out(z.row("dynamic_tyre_load_fl")), p.front.tyre_stiffness * (w(0) - x(3)), 1e-9);
  EXPECT_THROW(z.row("yaw"), std::out_of_range);
}

TEST(FullCarModel, RejectsNonPhysicalParameters) {
  VehicleParameters p = sedan_parameters();
  p.sprung_mass = -1.0;
  EXPECT_THROW(FullCarModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::model
