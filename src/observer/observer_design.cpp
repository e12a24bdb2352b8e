#include "semiactive/observer/observer_design.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/design_analysis.hpp"

namespace semiactive::observer {

ScaledModel scale(const AugmentedModel& model, const DesignSettings& settings) {
  ScaledModel s;
  s.T = settings.state_scale;
  s.F = noise_levels(settings);
  s.A = s.T.cwiseInverse().asDiagonal() * model.A * s.T.asDiagonal();
  s.C = s.F.cwiseInverse().asDiagonal() * model.C * s.T.asDiagonal();
  return s;
}

ScaledModel scale(const AugmentedModel& model, const std::vector<DampingVertex>& vertices,
                  const DesignSettings& settings) {
  ScaledModel s = scale(model, settings);
  for (const DampingVertex& v : vertices) {
    s.A_vertices.push_back(s.T.cwiseInverse().asDiagonal() * v.A * s.T.asDiagonal());
    s.C_vertices.push_back(s.F.cwiseInverse().asDiagonal() * v.C * s.T.asDiagonal());
  }
  return s;
}

namespace {

struct Checked {
  std::vector<std::complex<double>> poles;
  double pole_radius = 0.0, disk_distance = 0.0;
};

Checked check_poles(const AugmentedModel& model, const GainMatrix& L, double mu) {
  Checked c;
  c.poles = error_poles(model, L);
  for (const auto& z : c.poles) {
    c.pole_radius = std::max(c.pole_radius, std::abs(z));
    c.disk_distance = std::max(c.disk_distance, std::abs(z - mu));
  }
  return c;
}

}  // namespace

ObserverGain design_observer(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                             const DesignSettings& settings) {
  settings.validate();
  const AugmentedModel model = augment(discrete, settings.lambda);
  const OutputVector noise = noise_levels(settings);
  const DetectabilityReport report =
      check_detectability(model, settings.mu, settings.radius, settings.state_scale, noise);
  if (!report.detectable) throw std::invalid_argument("observer design refused: " + report.message);

  const std::vector<DampingVertex> vertices = damping_vertices(model, car);
  const bool robust_lmi = settings.method == DesignMethod::lmi && settings.robust_damping;
  const ScaledModel scaled = robust_lmi ? scale(model, vertices, settings) : scale(model, settings);
  ObserverGain gain;
  gain.vehicle = car.parameters().name;
  gain.ts = model.ts;
  gain.set = model.set;
  gain.lambda = settings.lambda;
  gain.mu = settings.mu;
  gain.radius = settings.radius;
  gain.noise_accel = settings.noise_accel;
  gain.noise_position = settings.noise_position;
  gain.state_scale = settings.state_scale;
  const auto to_physical = [&](const GainMatrix& Ls) -> GainMatrix {
    return scaled.T.asDiagonal() * Ls * scaled.F.cwiseInverse().asDiagonal();
  };

  bool designed = false;
  if (settings.method == DesignMethod::lmi) {
    const LmiSolution lmi = solve_h2_lmi(scaled, settings);
    std::string failure;
    if (lmi.csdp_code != 0 && lmi.csdp_code != 3)
      failure = lmi.status;
    else if (!lmi.L_scaled.allFinite())
      failure = lmi.status + ", gain not finite";
    else if (check_poles(model, to_physical(lmi.L_scaled), settings.mu).disk_distance >= settings.radius)
      failure = lmi.status + ", poles outside the disk";
    if (failure.empty()) {
      gain.L = to_physical(lmi.L_scaled);
      gain.method = DesignMethod::lmi;
      gain.robust_damping = lmi.vertices > 1;
      gain.gamma = lmi.gamma;
      std::ostringstream s;
      s << lmi.status
        << (lmi.vertices > 1 ? ", robust over " + std::to_string(lmi.vertices) + " damping vertices"
                             : ", nominal damping")
        << ", " << lmi.seconds << " s, objective " << lmi.dual_objective << ", min LMI eigenvalues "
        << lmi.min_eigenvalues(0) << ", " << lmi.min_eigenvalues(1) << ", " << lmi.min_eigenvalues(2);
      gain.solver_status = s.str();
      designed = true;
    } else if (!settings.fallback) {
      throw std::runtime_error("observer LMI design failed: " + failure);
    } else {
      gain.solver_status = "LMI failed (" + failure + "); Riccati fallback";
    }
  }
  if (!designed) {
    gain.L = to_physical(solve_riccati_gain(scaled, settings.mu, settings.radius, settings.riccati_weight));
    gain.method = DesignMethod::riccati;
    if (gain.solver_status.empty()) gain.solver_status = "Riccati (doubling): converged";
  }

  // Independent checks.
  const Checked checked = check_poles(model, gain.L, settings.mu);
  gain.poles = checked.poles;
  gain.pole_radius = checked.pole_radius;
  gain.disk_distance = checked.disk_distance;
  if (!(checked.disk_distance < settings.radius)) {
    std::ostringstream s;
    s << "observer design: a pole of A_obs - L C_obs lies " << checked.disk_distance
      << " from mu = " << settings.mu << ", outside the disk of radius " << settings.radius;
    throw std::runtime_error(s.str());
  }
  // At the damping vertices: the robust LMI claims every vertex's poles inside the disk.
  const VertexCheck vertex = check_vertices(vertices, gain.L, settings.mu);
  gain.vertex_radius = vertex.worst_radius;
  gain.vertex_disk_distance = vertex.worst_disk_distance;
  std::ostringstream at;
  at << "c = [" << vertex.worst_c.transpose() << "] N s/m";
  if (gain.robust_damping && !(vertex.worst_disk_distance < settings.radius)) {
    std::ostringstream s;
    s << "observer design: the robust LMI gain leaves a pole of A(c) - L C(c) " << vertex.worst_disk_distance
      << " from mu = " << settings.mu << ", outside the disk of radius " << settings.radius
      << " (worst spectral radius " << vertex.worst_radius << " at " << at.str() << ")";
    throw std::runtime_error(s.str());
  }
  if (!gain.robust_damping && !(vertex.worst_radius < 1.0)) {
    std::ostringstream s;
    s << "; WARNING: not robust to the damping: A(c) - L C(c) has spectral radius " << vertex.worst_radius
      << " at the damping vertex " << at.str() << " (the estimate can diverge while the damping switches)";
    gain.solver_status += s.str();
  }
  gain.h2_norm = h2_norm(model, gain.L, noise, settings.state_scale);
  if (gain.method == DesignMethod::riccati) gain.gamma = gain.h2_norm;
  if (!(gain.h2_norm <= gain.gamma * (1.0 + 1e-6) + 1e-9)) {
    std::ostringstream s;
    s << "observer design: the Lyapunov H2 norm " << gain.h2_norm << " exceeds the LMI bound gamma "
      << gain.gamma;
    throw std::runtime_error(s.str());
  }
  return gain;
}

ObserverGain design_observer(const model::FullCarModel& car, double ts, model::MeasurementSet set,
                             const DesignSettings& settings) {
  return design_observer(car, model::discretise(car, ts, set), settings);
}

}  // namespace semiactive::observer
