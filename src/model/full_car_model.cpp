#include "semiactive/model/full_car_model.hpp"

#include <stdexcept>

namespace semiactive::model {

std::string_view to_string(MeasurementSet set) {
  return set == MeasurementSet::slides ? "slides" : "production";
}

MeasurementSet parse_measurement_set(std::string_view name) {
  if (name == "slides") return MeasurementSet::slides;
  if (name == "production") return MeasurementSet::production;
  throw std::invalid_argument("unknown measurement set '" + std::string(name) +
                              "' (expected 'slides' or 'production')");
}

int OutputMap::row(std::string_view name) const {
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  throw std::out_of_range("unknown output '" + std::string(name) + "'");
}

FullCarModel::FullCarModel(VehicleParameters parameters) : parameters_(std::move(parameters)) {
  const VehicleParameters& p = parameters_;
  validate(p);

  corner_map_ << 1.0, p.tf, -p.lf,  //
      1.0, -p.tf, -p.lf,            //
      1.0, p.tr, p.lr,              //
      1.0, -p.tr, p.lr;
  deflection_map_.setZero();
  deflection_map_.leftCols<3>() = corner_map_;
  deflection_map_.rightCols<4>() = -Eigen::Matrix4d::Identity();
  // Selects the wheel coordinates of q.
  DeflectionMap wheel_map = DeflectionMap::Zero();
  wheel_map.rightCols<4>().setIdentity();

  CornerVector spring, damping, tyre, unsprung;
  for (int c = 0; c < kCorners; ++c) {
    const AxleParameters& axle = p.axle(c);
    spring(c) = axle.spring_stiffness;
    damping(c) = axle.nominal_damping;
    tyre(c) = axle.tyre_stiffness;
    unsprung(c) = axle.unsprung_mass;
  }

  mass_.setZero();
  mass_(0, 0) = p.sprung_mass;
  mass_(1, 1) = p.roll_inertia;
  mass_(2, 2) = p.pitch_inertia;
  mass_.diagonal().tail<4>() = unsprung;

  // Virtual work: the suspension acts through E, the tyres through the wheel coordinates.
  stiffness_ = deflection_map_.transpose() * spring.asDiagonal() * deflection_map_ +
               wheel_map.transpose() * tyre.asDiagonal() * wheel_map;
  damping_ = deflection_map_.transpose() * damping.asDiagonal() * deflection_map_;

  const PositionMatrix mass_inverse = mass_.diagonal().cwiseInverse().asDiagonal();
  a_undamped_.setZero();
  a_undamped_.topRightCorner<kPositions, kPositions>().setIdentity();
  a_undamped_.bottomLeftCorner<kPositions, kPositions>() = -mass_inverse * stiffness_;
  a_ = a_undamped_;
  a_.bottomRightCorner<kPositions, kPositions>() = -mass_inverse * damping_;

  b1_.setZero();
  b1_.bottomRows<kPositions>() = mass_inverse * wheel_map.transpose() * tyre.asDiagonal();
  b2_.setZero();
  b2_.bottomRows<kPositions>() = -mass_inverse * deflection_map_.transpose();
}

MeasurementMap FullCarModel::measurements(MeasurementSet set) const {
  MeasurementMap m;
  m.set = set;
  // Corner body accelerations: T times the body rows of x_dot.
  m.C.topRows<4>() = corner_map_ * a_.middleRows<3>(state::velocity);
  m.D1.topRows<4>() = corner_map_ * b1_.middleRows<3>(state::velocity);
  m.D2.topRows<4>() = corner_map_ * b2_.middleRows<3>(state::velocity);
  m.C.bottomRows<4>().setZero();
  m.D1.bottomRows<4>().setZero();
  m.D2.bottomRows<4>().setZero();
  for (int c = 0; c < kCorners; ++c) m.names.push_back("body_acceleration_" + std::string(kCornerNames[c]));
  if (set == MeasurementSet::slides) {
    m.C.block<4, 4>(4, state::wheel_fl).setIdentity();
    for (int c = 0; c < kCorners; ++c)
      m.names.push_back("wheel_displacement_" + std::string(kCornerNames[c]));
  } else {
    m.C.block<4, kPositions>(4, 0) = deflection_map_;
    for (int c = 0; c < kCorners; ++c) m.names.push_back("deflection_" + std::string(kCornerNames[c]));
  }
  return m;
}

OutputMap FullCarModel::performance_outputs() const {
  constexpr int rows = 4 + 5 * kCorners;
  OutputMap z;
  z.C = Eigen::MatrixXd::Zero(rows, kStates);
  z.D1 = Eigen::MatrixXd::Zero(rows, kRoadInputs);
  z.D2 = Eigen::MatrixXd::Zero(rows, kDamperInputs);
  z.names = {"heave_acceleration", "roll", "pitch", "heave"};
  z.C.row(0) = a_.row(state::velocity + state::heave);
  z.D1.row(0) = b1_.row(state::velocity + state::heave);
  z.D2.row(0) = b2_.row(state::velocity + state::heave);
  z.C(1, state::roll) = 1.0;
  z.C(2, state::pitch) = 1.0;
  z.C(3, state::heave) = 1.0;
  int r = 4;
  for (int c = 0; c < kCorners; ++c) {
    const std::string corner(kCornerNames[c]);
    const double kt = parameters_.axle(c).tyre_stiffness;
    z.names.push_back("deflection_" + corner);
    z.C.block<1, kPositions>(r++, 0) = deflection_map_.row(c);
    z.names.push_back("deflection_rate_" + corner);
    z.C.block<1, kPositions>(r++, kPositions) = deflection_map_.row(c);
    z.names.push_back("tyre_deflection_" + corner);
    z.C(r, state::wheel_fl + c) = 1.0;
    z.D1(r++, c) = -1.0;
    z.names.push_back("dynamic_tyre_load_" + corner);
    z.C(r, state::wheel_fl + c) = -kt;
    z.D1(r++, c) = kt;
    z.names.push_back("body_acceleration_" + corner);
    z.C.row(r) = corner_map_.row(c) * a_.middleRows<3>(state::velocity);
    z.D1.row(r) = corner_map_.row(c) * b1_.middleRows<3>(state::velocity);
    z.D2.row(r++) = corner_map_.row(c) * b2_.middleRows<3>(state::velocity);
  }
  return z;
}

std::vector<std::string> FullCarModel::state_names() {
  std::vector<std::string> q = {"z_s", "theta", "phi", "z_us_fl", "z_us_fr", "z_us_rl", "z_us_rr"};
  std::vector<std::string> names = q;
  for (const std::string& n : q) names.push_back(n + "_dot");
  return names;
}

std::vector<std::string> FullCarModel::road_names() {
  return {"z_r_fl", "z_r_fr", "z_r_rl", "z_r_rr"};
}

std::vector<std::string> FullCarModel::input_names() {
  return {"u_fl", "u_fr", "u_rl", "u_rr"};
}

}  // namespace semiactive::model
