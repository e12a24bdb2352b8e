// One period of the LPV MPC on an ECU-like program: the car's parameters in code (no file reader), the
// discrete model, lpv-mpc at the settings it has by name (control::lpv_mpc_settings: the "balanced" tuning,
// as the program, the C interface and Python run it), one command for a car whose left wheels just rose.
// Exit status 0 when the command is finite, inside [c_min, c_max], not a fallback, and differs from the
// passive damping (the law reacted to the state).
#include <cmath>
#include <cstdio>

#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/discretisation.hpp"
#include "semiactive/model/full_car_model.hpp"

int main() {
  using namespace semiactive;
  model::VehicleParameters p;
  p.name = "sedan";
  p.sprung_mass = 1380.0;
  p.roll_inertia = 450.0;
  p.pitch_inertia = 2440.0;
  p.lf = 1.25;
  p.lr = 1.51;
  p.tf = 0.74;
  p.tr = 0.74;
  p.front = {40.0, 19960.0, 1290.0, 175500.0};
  p.rear = {35.5, 17500.0, 1620.0, 175500.0};
  p.damper = {300.0, 4000.0, 0.01, 0.08};
  model::validate(p);

  const model::FullCarModel car(p);
  const model::DiscreteModel discrete = model::discretise(car);
  const control::LpvMpcSettings settings = control::lpv_mpc_settings(p);
  control::LpvMpc law(car, discrete, settings);

  // The passive car 20 periods after its left wheels met a 2 cm step.
  const model::CornerVector road(0.02, 0.006, 0.02, 0.006);
  model::StateVector x = model::StateVector::Zero();
  for (int k = 0; k < 20; ++k) x = discrete.Ad * x + discrete.B1d * road;

  control::ControllerInput input;
  input.state = &x;
  input.road = &road;
  const control::DampingCommand command = law.compute(input);

  const model::DampingBounds bounds = model::DampingBounds::of(p);
  bool admissible = !command.fallback;
  double change = 0.0;
  for (int c = 0; c < 4; ++c) {
    const double d = command.damping(c);
    admissible = admissible && std::isfinite(d) && d >= bounds.c_min && d <= bounds.c_max;
    change = std::fmax(change, std::fabs(d - bounds.nominal(c)));
  }
  std::printf(
      "%s (tuning %.*s, horizon %d, %d blocks): damping %.1f %.1f %.1f %.1f N s/m, %d iterations, fallback "
      "%d\n",
      std::string(law.name()).c_str(), static_cast<int>(control::kRealtimeMpcTuning.size()),
      control::kRealtimeMpcTuning.data(), settings.cost.horizon, settings.cost.input_blocks,
      command.damping(0), command.damping(1), command.damping(2), command.damping(3),
      command.solver_iterations, command.fallback ? 1 : 0);
  return admissible && change > 1.0 ? 0 : 1;
}
