#pragma once
/// The one interface every semi-active control law implements, from passive to the LPV MPC.
///
/// Every Ts the simulator (or an ECU loop) hands the law the measurement and the current estimate of
/// the state and of the road under the wheels (the true ones when no observer runs) and receives the
/// four damping commands. compute() is the real-time path: it must not allocate, throw or block, and it
/// always returns finite damping inside [c_min, c_max]; when it cannot compute its law it returns its
/// safe command and sets `fallback`. The caller times compute(), so every law is timed the same way.
#include <string_view>

#include <Eigen/Dense>

#include "semiactive/model/full_car_model.hpp"

namespace semiactive::control {

/// What a road sensor ahead of the front axle (camera, lidar) tells of the coming periods.
struct RoadPreview {
  /// Column j: the road height under fl, fr, rl, rr at t + j Ts [m] as the sensor saw it; 4 x capacity.
  Eigen::Matrix<double, 4, Eigen::Dynamic> heights;
  int periods = 0;  ///< columns that hold a measurement (the sensor's reach at the current speed)
};

/// What a law sees at step k. References stay valid only during compute().
struct ControllerInput {
  double time = 0.0;                                      ///< t [s]
  const model::MeasurementVector* measurement = nullptr;  ///< y[k] (8), see model::MeasurementSet
  const model::StateVector* state = nullptr;              ///< x[k] estimate (14)
  const model::CornerVector* road = nullptr;              ///< road heights under the wheels, estimate [m]
  double speed_mps = 0.0;                                 ///< vehicle speed [m/s] (0: unknown)
  const RoadPreview* preview = nullptr;                   ///< look-ahead road sensor, when the car has one
};

struct DampingCommand {
  model::CornerVector damping = model::CornerVector::Zero();  ///< c per corner [N s/m], in [c_min, c_max]
  bool fallback = false;      ///< the law could not compute and returned its safe command
  int solver_iterations = 0;  ///< Newton steps or similar, 0 for laws without a solver
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Name as selected on the command line ("skyhook", "lpv-mpc", ...).
  virtual std::string_view name() const = 0;
  /// Forget all internal state (warm starts, filters) before a new run.
  virtual void reset() {}
  /// The control step. Real-time path: no allocation, no exception, finite admissible command.
  virtual DampingCommand compute(const ControllerInput& input) noexcept = 0;
};

}  // namespace semiactive::control
