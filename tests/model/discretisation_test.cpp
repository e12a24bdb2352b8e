#include "semiactive/model/discretisation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "sedan.hpp"

namespace semiactive::model {
namespace {

using Input = Eigen::Matrix<double, 8, 1>;  // road (4) then damper force (4)

// Classical RK4 of x_dot = A x + B v(t) over [0, T] with n steps.
StateVector rk4(const FullCarModel& car, StateVector x, const std::function<Input(double)>& v, double t_end,
                int steps) {
  Eigen::Matrix<double, kStates, 8> b;
  b << car.B1(), car.B2();
  const double h = t_end / steps;
  auto f = [&](double t, const StateVector& s) -> StateVector { return car.A() * s + b * v(t); };
  for (int i = 0; i < steps; ++i) {
    const double t = i * h;
    const StateVector k1 = f(t, x), k2 = f(t + h / 2, x + h / 2 * k1), k3 = f(t + h / 2, x + h / 2 * k2),
                      k4 = f(t + h, x + h * k3);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

StateVector zoh_step(const DiscreteModel& d, const StateVector& x, const Input& v) {
  return d.Ad * x + d.B1d * v.head<4>() + d.B2d * v.tail<4>();
}

TEST(Discretisation, ZohMatchesFineRk4ForAStepInput) {
  const FullCarModel car(testing::sedan_parameters());
  const DiscreteModel d = discretise(car, 0.005);
  Input step;
  step << 0.02, 0.02, 0.0, -0.01, 300.0, -200.0, 0.0, 100.0;
  StateVector x = StateVector::Zero(), reference = StateVector::Zero();
  for (int k = 0; k < 200; ++k) {  // one second
    x = zoh_step(d, x, step);
    reference = rk4(
        car, reference, [&](double) { return step; }, 0.005, 50);
  }
  EXPECT_LT((x - reference).cwiseAbs().maxCoeff(), 1e-9 * reference.cwiseAbs().maxCoeff());
}

TEST(Discretisation, ZohMatchesFineRk4ForASampledSineInput) {
  const FullCarModel car(testing::sedan_parameters());
  const double ts = 0.005;
  const DiscreteModel d = discretise(car, ts);
  auto sine = [](double t) {
    Input v;
    const double s = std::sin(2 * std::numbers::pi * 1.5 * t);
    v << 0.01 * s, 0.01 * s, -0.01 * s, 0.0, 200 * s, 0.0, -100 * s, 50 * s;
    return v;
  };
  StateVector x = StateVector::Zero(), held = StateVector::Zero(), smooth = StateVector::Zero();
  for (int k = 0; k < 400; ++k) {
    const Input vk = sine(k * ts);
    x = zoh_step(d, x, vk);
    // The zero-order hold is exact for the held input ...
    held = rk4(
        car, held, [&](double) { return vk; }, ts, 50);
    // ... and within the hold error of the smooth one.
    smooth = rk4(
        car, smooth, [&](double t) { return sine(k * ts + t); }, ts, 50);
  }
  EXPECT_LT((x - held).cwiseAbs().maxCoeff(), 1e-9 * held.cwiseAbs().maxCoeff());
  EXPECT_LT((x - smooth).cwiseAbs().maxCoeff(), 0.1 * smooth.cwiseAbs().maxCoeff());
}

TEST(Discretisation, DiscretePassiveCarIsStableAndKeepsStaticGain) {
  const FullCarModel car(testing::sedan_parameters());
  for (double ts : {0.001, 0.005, 0.02}) {
    const DiscreteModel d = discretise(car, ts);
    EXPECT_LT(d.Ad.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << "Ts " << ts;
    // Same steady state in discrete and continuous time.
    const CornerVector w(0.01, 0.02, 0.0, -0.01);
    const StateVector continuous = car.A().partialPivLu().solve(-car.B1() * w);
    const StateVector discrete = (StateMatrix::Identity() - d.Ad).partialPivLu().solve(d.B1d * w);
    EXPECT_LT((continuous - discrete).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Discretisation, RejectsNonPositiveSamplingPeriod) {
  const FullCarModel car(testing::sedan_parameters());
  EXPECT_THROW(discretise(car, 0.0), std::invalid_argument);
  EXPECT_THROW(discretise(car, -0.005), std::invalid_argument);
  EXPECT_THROW(discretise(car, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace semiactive::model
