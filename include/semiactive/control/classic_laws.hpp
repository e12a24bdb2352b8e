#pragma once
/// The classic semi-active laws, each applied per corner:
/// - passive: constant damping (nominal, soft = c_min, hard = c_max);
/// - Skyhook (Karnopp 1974): two-state, c_max when z_s_dot z_def_dot > 0; or its continuous version,
///   c = c_sky z_s_dot / z_def_dot clamped, which tracks the ideal sky-hook force -c_sky z_s_dot;
/// - Groundhook: c_max when z_us_dot z_def_dot < 0 (continuous: c = -c_gnd z_us_dot / z_def_dot);
/// - hybrid Skyhook-Groundhook: c = alpha c_sky-part + (1 - alpha) c_gnd-part;
/// - ADD, acceleration-driven damper (Savaresi et al. 2005): c_max when z_s_ddot z_def_dot > 0;
/// - mixed SH-ADD (Savaresi and Spelta 2007): ADD when z_s_ddot^2 > alpha^2 z_s_dot^2, Skyhook otherwise.
/// Signs: the damper pushes the body with -c z_def_dot and the wheel with +c z_def_dot.
#include <memory>

#include "semiactive/control/controller.hpp"
#include "semiactive/model/damping_bounds.hpp"

namespace semiactive::control {

struct PassiveSettings {
  enum class Level { nominal, soft, hard } level = Level::nominal;
};

struct SkyhookSettings {
  bool continuous = false;      ///< false: two-state (on-off); true: continuous approximation
  double sky_damping = 2500.0;  ///< c_sky of the ideal sky-hook damper, continuous version [N s/m]
  double epsilon = 1e-3;        ///< deflection rates below this count as zero [m/s]
};

struct GroundhookSettings {
  bool continuous = false;
  double ground_damping = 2500.0;  ///< c_gnd [N s/m]
  double epsilon = 1e-3;           ///< [m/s]
};

struct HybridSettings {
  double alpha = 0.5;  ///< weight of the sky-hook part, in [0, 1] (1: Skyhook, 0: Groundhook)
};

struct ShAddSettings {
  double alpha = 2.0 * 3.141592653589793 * 1.6;  ///< crossover frequency between Skyhook and ADD [rad/s]
};

std::unique_ptr<Controller> make_passive(const model::FullCarModel& car, PassiveSettings s);
std::unique_ptr<Controller> make_skyhook(const model::FullCarModel& car, SkyhookSettings s);
std::unique_ptr<Controller> make_groundhook(const model::FullCarModel& car, GroundhookSettings s);
std::unique_ptr<Controller> make_hybrid(const model::FullCarModel& car, HybridSettings s);
std::unique_ptr<Controller> make_add(const model::FullCarModel& car);
std::unique_ptr<Controller> make_sh_add(const model::FullCarModel& car, ShAddSettings s);

}  // namespace semiactive::control
