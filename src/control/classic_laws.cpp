#include "semiactive/control/classic_laws.hpp"

#include <cmath>

#include "semiactive/control/corner_signals.hpp"

namespace semiactive::control {

namespace {

/// Common part: the car, its bounds, and the per-corner law.
class CornerLaw : public Controller {
 public:
  CornerLaw(const model::FullCarModel& car, std::string_view name)
      : car_(&car), bounds_(model::DampingBounds::of(car.parameters())), name_(name) {}
  std::string_view name() const override { return name_; }
  DampingCommand compute(const ControllerInput& in) noexcept override {
    DampingCommand command;
    const CornerSignals s = CornerSignals::from(*car_, in);
    // A non-finite estimate or measurement: nominal damping, and say so (a switching law would
    // otherwise read a NaN comparison as "off" and return c_min silently).
    if (!(s.body_velocity.allFinite() && s.wheel_velocity.allFinite() && s.body_acceleration.allFinite())) {
      command.damping = bounds_.nominal;
      command.fallback = true;
      return command;
    }
    for (int c = 0; c < model::kCorners; ++c) command.damping(c) = corner(s, c);
    command.fallback = !bounds_.clamp(command.damping);
    return command;
  }

 protected:
  virtual double corner(const CornerSignals& s, int c) const noexcept = 0;
  double on_off(bool on) const noexcept { return on ? bounds_.c_max : bounds_.c_min; }
  /// The damping that realises a desired damper force (on the wheel side: +c z_def_dot) at this rate.
  double realise(double wheel_side_force, double deflection_rate, double epsilon) const noexcept {
    if (std::fabs(deflection_rate) < epsilon) return bounds_.c_min;
    const double c = wheel_side_force / deflection_rate;
    return c <= bounds_.c_min ? bounds_.c_min : std::fmin(c, bounds_.c_max);
  }
  const model::FullCarModel* car_;
  model::DampingBounds bounds_;

 private:
  std::string_view name_;
};

class Passive final : public CornerLaw {
 public:
  Passive(const model::FullCarModel& car, PassiveSettings s)
      : CornerLaw(car, s.level == PassiveSettings::Level::nominal ? "passive"
                       : s.level == PassiveSettings::Level::soft  ? "soft"
                                                                  : "hard"),
        level_(s.level) {}

 protected:
  double corner(const CornerSignals&, int c) const noexcept override {
    switch (level_) {
      case PassiveSettings::Level::soft:
        return bounds_.c_min;
      case PassiveSettings::Level::hard:
        return bounds_.c_max;
      default:
        return bounds_.nominal(c);
    }
  }

 private:
  PassiveSettings::Level level_;
};

class Skyhook final : public CornerLaw {
 public:
  Skyhook(const model::FullCarModel& car, SkyhookSettings s)
      : CornerLaw(car, s.continuous ? "skyhook-continuous" : "skyhook"), s_(s) {}

 protected:
  double corner(const CornerSignals& x, int c) const noexcept override {
    const double v = x.body_velocity(c), r = x.deflection_rate(c);
    if (!s_.continuous) return on_off(v * r > 0.0);
    // Body-side force -c r should equal -c_sky v: wheel-side force c r = c_sky v.
    return realise(s_.sky_damping * v, r, s_.epsilon);
  }

 private:
  SkyhookSettings s_;
};

class Groundhook final : public CornerLaw {
 public:
  Groundhook(const model::FullCarModel& car, GroundhookSettings s)
      : CornerLaw(car, s.continuous ? "groundhook-continuous" : "groundhook"), s_(s) {}

 protected:
  double corner(const CornerSignals& x, int c) const noexcept override {
    const double v = x.wheel_velocity(c), r = x.deflection_rate(c);
    if (!s_.continuous) return on_off(v * r < 0.0);
    return realise(-s_.ground_damping * v, r, s_.epsilon);  // wheel-side force -c_gnd z_us_dot
  }

 private:
  GroundhookSettings s_;
};

class Hybrid final : public CornerLaw {
 public:
  Hybrid(const model::FullCarModel& car, HybridSettings s) : CornerLaw(car, "hybrid"), s_(s) {}

 protected:
  double corner(const CornerSignals& x, int c) const noexcept override {
    const double r = x.deflection_rate(c);
    const double sky = on_off(x.body_velocity(c) * r > 0.0);
    const double ground = on_off(x.wheel_velocity(c) * r < 0.0);
    return s_.alpha * sky + (1.0 - s_.alpha) * ground;
  }

 private:
  HybridSettings s_;
};

class Add final : public CornerLaw {
 public:
  explicit Add(const model::FullCarModel& car) : CornerLaw(car, "add") {}

 protected:
  double corner(const CornerSignals& x, int c) const noexcept override {
    return on_off(x.body_acceleration(c) * x.deflection_rate(c) > 0.0);
  }
};

class ShAdd final : public CornerLaw {
 public:
  ShAdd(const model::FullCarModel& car, ShAddSettings s) : CornerLaw(car, "sh-add"), s_(s) {}

 protected:
  double corner(const CornerSignals& x, int c) const noexcept override {
    const double a = x.body_acceleration(c), v = x.body_velocity(c), r = x.deflection_rate(c);
    // Above the crossover frequency the acceleration dominates: ADD; below it, Skyhook.
    const bool add_region = a * a > s_.alpha * s_.alpha * v * v;
    return on_off(add_region ? a * r > 0.0 : v * r > 0.0);
  }

 private:
  ShAddSettings s_;
};

}  // namespace

std::unique_ptr<Controller> make_passive(const model::FullCarModel& car, PassiveSettings s) {
  return std::make_unique<Passive>(car, s);
}
std::unique_ptr<Controller> make_skyhook(const model::FullCarModel& car, SkyhookSettings s) {
  return std::make_unique<Skyhook>(car, s);
}
std::unique_ptr<Controller> make_groundhook(const model::FullCarModel& car, GroundhookSettings s) {
  return std::make_unique<Groundhook>(car, s);
}
std::unique_ptr<Controller> make_hybrid(const model::FullCarModel& car, HybridSettings s) {
  return std::make_unique<Hybrid>(car, s);
}
std::unique_ptr<Controller> make_add(const model::FullCarModel& car) {
  return std::make_unique<Add>(car);
}
std::unique_ptr<Controller> make_sh_add(const model::FullCarModel& car, ShAddSettings s) {
  return std::make_unique<ShAdd>(car, s);
}

}  // namespace semiactive::control
