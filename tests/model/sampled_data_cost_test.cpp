#include "semiactive/model/sampled_data_cost.hpp"

#include <gtest/gtest.h>

#include <random>

#include "semiactive/io/vehicle_file.hpp"
#include "semiactive/model/full_car_model.hpp"

namespace semiactive::model {
namespace {

struct HeaveAcceleration {
  FullCarModel car{io::load_vehicle(io::data_directory() / "vehicles" / "sedan.toml")};
  Eigen::MatrixXd held;  // [B2 B1]: damper forces beyond nominal, road heights
  Eigen::RowVectorXd h;  // heave acceleration on [x; v; w]
  HeaveAcceleration() : held(kStates, 8), h(kStates + 8) {
    held << car.B2(), car.B1();
    const OutputMap z = car.performance_outputs();
    const int a = z.row("heave_acceleration");
    h << z.C.row(a), z.D2.row(a), z.D1.row(a);
  }
};

/// (1/Ts) int_0^Ts y^2 dt by composite Simpson over an RK4 simulation of x_dot = A x + B u: no matrix
/// exponential, the independent method.
double mean_square_by_quadrature(const HeaveAcceleration& m, const Eigen::VectorXd& z0, double ts,
                                 int intervals) {
  const Eigen::MatrixXd& A = m.car.A();
  const Eigen::VectorXd u = z0.tail(8), forcing = m.held * u;
  Eigen::VectorXd x = z0.head(kStates);
  auto y = [&](const Eigen::VectorXd& xs) { return m.h.head(kStates).dot(xs) + m.h.tail(8).dot(u); };
  auto f = [&](const Eigen::VectorXd& xs) -> Eigen::VectorXd { return A * xs + forcing; };
  const double dt = ts / intervals;
  double sum = 0.0;
  for (int i = 0; i <= intervals; ++i) {
    const double weight = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += weight * y(x) * y(x);
    if (i == intervals) break;
    const Eigen::VectorXd k1 = f(x), k2 = f(x + dt / 2 * k1), k3 = f(x + dt / 2 * k2), k4 = f(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return sum * dt / 3.0 / ts;
}

TEST(SampledDataCost, EqualsTheQuadratureOfTheContinuousHeaveAcceleration) {
  const HeaveAcceleration m;
  const double ts = 0.005;
  const Eigen::MatrixXd M = period_mean_square(m.car.A(), m.held, m.h, ts);
  std::mt19937 gen(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd z(kStates + 8);
    for (int i = 0; i < kStates; ++i) z(i) = (i < kPositions ? 0.01 : 0.2) * n(gen);
    for (int i = 0; i < 4; ++i) z(kStates + i) = 500.0 * n(gen);     // N beyond nominal
    for (int i = 0; i < 4; ++i) z(kStates + 4 + i) = 0.01 * n(gen);  // m of road
    const double exact = z.dot(M * z), quadrature = mean_square_by_quadrature(m, z, ts, 2000);
    EXPECT_NEAR(exact, quadrature, 1e-8 * quadrature) << trial;
    // ... and it is not the sample at the period's start: the signal moves within 5 ms.
    EXPECT_GT(std::fabs(exact - std::pow(m.h.dot(z), 2)), 1e-4 * exact) << trial;
  }
}

TEST(SampledDataCost, IsSymmetricPsdAndTendsToTheSampleAsThePeriodShrinks) {
  const HeaveAcceleration m;
  const Eigen::MatrixXd M = period_mean_square(m.car.A(), m.held, m.h, 0.005);
  EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
  EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
  const Eigen::MatrixXd G = psd_factor(M);
  EXPECT_LT((G.transpose() * G - M).cwiseAbs().maxCoeff(), 1e-10 * M.cwiseAbs().maxCoeff());
  const Eigen::MatrixXd hh = m.h.transpose() * m.h;
  const Eigen::MatrixXd tiny = period_mean_square(m.car.A(), m.held, m.h, 1e-7);
  EXPECT_LT((tiny - hh).cwiseAbs().maxCoeff(), 1e-4 * hh.cwiseAbs().maxCoeff());
}

TEST(SampledDataCost, RejectsBadInput) {
  const HeaveAcceleration m;
  EXPECT_THROW(period_mean_square(m.car.A(), m.held, m.h, 0.0), std::invalid_argument);
  EXPECT_THROW(period_mean_square(m.car.A(), m.held, m.h.head(5), 0.005), std::invalid_argument);
  Eigen::MatrixXd bad = m.car.A();
  bad(0, 0) = std::nan("");
  EXPECT_THROW(period_mean_square(bad, m.held, m.h, 0.005), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::model
