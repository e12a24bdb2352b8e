#include "semiactive/observer_design/observer_design.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "semiactive/model/discretisation.hpp"
#include "semiactive/observer/design_analysis.hpp"

namespace semiactive::observer_design {

// The design works on the online observer's model, gains and settings throughout.
using namespace observer;

ScaledModel scale(const AugmentedModel& model, const DesignSettings& settings) {
  ScaledModel s;
  s.T = settings.state_scale;
  s.F = noise_levels(settings);
  s.A = s.T.cwiseInverse().asDiagonal() * model.A * s.T.asDiagonal();
  s.C = s.F.cwiseInverse().asDiagonal() * model.C * s.T.asDiagonal();
  return s;
}

ScaledModel scale_filtered(const AugmentedModel& model, const model::FullCarModel& car,
                           const std::vector<DampingVertex>& vertices, const DesignSettings& settings) {
  ScaledModel s = scale(model, settings);
  const AugmentedMatrix T = s.T.asDiagonal(), Tinv = s.T.cwiseInverse().asDiagonal();
  const Eigen::Matrix<double, kOutputs, kOutputs> Finv = s.F.cwiseInverse().asDiagonal();
  s.C = Finv * model.C * model.A * T;  // nominal pair (A_obs, C_obs A_obs)
  s.gains = settings.damping == DampingDesign::scheduled ? schedule_size(settings.schedule) : 1;
  s.h2_at_vertices = settings.h2_at_vertices;
  const DampingBox box = damping_box(car);
  ScheduleWeights w;
  const auto weights = [&](const model::CornerVector& c) {
    if (s.gains == 1) return std::vector<double>{1.0};
    schedule_weights(settings.schedule, box, c, w);
    return std::vector<double>(w.data(), w.data() + s.gains);
  };
  for (const DampingVertex& v : vertices) {
    s.A_vertices.push_back(Tinv * v.A * T);
    s.C_vertices.push_back(Finv * v.C * v.A * T);
    s.vertex_weights.push_back(weights(v.c));
  }
  s.nominal_weights = weights(box.c_nom);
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

namespace {

std::string figures(const VertexCheck& check) {
  std::ostringstream at;
  at << "c = [" << check.worst_c.transpose() << "] N s/m";
  return at.str();
}

/// A gain of the scaled coordinates in physical ones: L = T L_s F^-1.
GainMatrix to_physical(const ScaledModel& scaled, const GainMatrix& Ls) {
  return scaled.T.asDiagonal() * Ls * scaled.F.cwiseInverse().asDiagonal();
}

/// The gain's record of what it was designed for: the car, the period, the sensors and the settings.
ObserverGain design_record(const model::FullCarModel& car, const AugmentedModel& model,
                           const DesignSettings& settings, const DampingBox& box) {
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
  gain.box = box;
  return gain;
}

/// The solver's status as the gain file keeps it: the design's kind and the SDP's size and figures.
std::string lmi_status(const LmiSolution& lmi, const ScaledModel& scaled, const DesignSettings& settings,
                       bool vertex_lmi) {
  std::ostringstream s;
  s << lmi.status;
  if (!vertex_lmi)
    s << ", nominal damping";
  else if (settings.damping == DampingDesign::robust)
    s << ", robust: one gain for " << lmi.vertices << " damping vertices";
  else
    s << ", scheduled (" << to_string(settings.schedule) << ", " << scaled.gains << " gains) over "
      << lmi.vertices << " damping vertices";
  if (vertex_lmi) s << ", H2 " << (settings.h2_at_vertices ? "at every vertex" : "at c_nom");
  s << ", " << lmi.variables << " variables, " << lmi.blocks << " blocks, " << lmi.seconds << " s, objective "
    << lmi.dual_objective << ", min LMI eigenvalues " << lmi.min_eigenvalues(0) << ", "
    << lmi.min_eigenvalues(1) << ", " << lmi.min_eigenvalues(2);
  return s.str();
}

/// The LMI design into `gain`: true when its gain is usable (the SDP solved, the gain finite, its nominal
/// poles in the disk); false with the reason in solver_status when the Riccati fallback is to design
/// instead. Throws std::runtime_error when the LMIs fail and settings.fallback is off.
bool design_by_lmi(ObserverGain& gain, const AugmentedModel& model, const ScaledModel& scaled,
                   const DesignSettings& settings, bool vertex_lmi) {
  const LmiSolution lmi = solve_h2_lmi(scaled, settings);
  std::string failure;
  ObserverGain candidate = gain;
  if (lmi.csdp_code != 0 && lmi.csdp_code != 3) {
    failure = lmi.status;
  } else if (!lmi.L_scaled.allFinite()) {
    failure = lmi.status + ", gain not finite";
  } else if (vertex_lmi) {
    candidate.damping = settings.damping;
    candidate.schedule = settings.schedule;
    for (const GainMatrix& Ms : lmi.L_gains_scaled) candidate.filter_gains.push_back(to_physical(scaled, Ms));
    candidate.L = model.A * filter_gain_at(candidate, model, gain.box.c_nom);
  } else {
    candidate.L = to_physical(scaled, lmi.L_scaled);
  }
  if (failure.empty() && check_poles(model, candidate.L, settings.mu).disk_distance >= settings.radius)
    failure = lmi.status + ", poles outside the disk";
  if (!failure.empty()) {
    if (!settings.fallback) throw std::runtime_error("observer LMI design failed: " + failure);
    gain.solver_status = "LMI failed (" + failure + "); Riccati fallback (nominal damping)";
    return false;
  }
  gain = candidate;
  gain.method = DesignMethod::lmi;
  gain.gamma = lmi.gamma;
  gain.solver_status = lmi_status(lmi, scaled, settings, vertex_lmi);
  return true;
}

/// The nominal poles, strictly inside the disk (else std::runtime_error), into the gain's record.
void check_nominal_poles(ObserverGain& gain, const AugmentedModel& model, const DesignSettings& settings) {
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
}

/// The observer's error matrix at the damping vertices (guaranteed inside the disk by the robust and
/// scheduled LMIs, else std::runtime_error; a nominal gain gets a warning) and at random interior points
/// (evidence only), into the gain's record.
void check_damping(ObserverGain& gain, const AugmentedModel& model, const model::FullCarModel& car,
                   const std::vector<DampingVertex>& vertices, const DesignSettings& settings) {
  const VertexCheck vertex = check_vertices(vertices, gain, model, settings.mu);
  gain.vertex_radius = vertex.worst_radius;
  gain.vertex_disk_distance = vertex.worst_disk_distance;
  gain.vertex_radii = vertex.radii;
  if (gain.robust_damping() && !(vertex.worst_disk_distance < settings.radius)) {
    std::ostringstream s;
    s << "observer design: the " << to_string(gain.damping) << " LMI gain leaves a pole of the error matrix "
      << vertex.worst_disk_distance << " from mu = " << settings.mu << ", outside the disk of radius "
      << settings.radius << " (worst spectral radius " << vertex.worst_radius << " at " << figures(vertex)
      << ")";
    throw std::runtime_error(s.str());
  }
  if (!gain.robust_damping() && !(vertex.worst_radius < 1.0)) {
    std::ostringstream s;
    s << "; WARNING: not robust to the damping: the error matrix has spectral radius " << vertex.worst_radius
      << " at the damping vertex " << figures(vertex)
      << " (the estimate can diverge while the damping switches)";
    gain.solver_status += s.str();
  }
  gain.interior_samples = settings.interior_samples;
  if (settings.interior_samples > 0) {
    const VertexCheck sampled =
        check_vertices(sample_damping_box(model, car, settings.interior_samples), gain, model, settings.mu);
    gain.sampled_radius = sampled.worst_radius;
    gain.sampled_disk_distance = sampled.worst_disk_distance;
  }
}

/// The Lyapunov H2 norm of the estimation error, which must not exceed the LMI's bound gamma (else
/// std::runtime_error): the predictor's for a nominal gain, the filtered error's at c_nom (or the worst
/// vertex when the H2 LMIs were written at every vertex) for a robust or scheduled one.
void check_h2_norm(ObserverGain& gain, const AugmentedModel& model, const model::FullCarModel& car,
                   const std::vector<DampingVertex>& vertices, const DesignSettings& settings) {
  const OutputVector noise = noise_levels(settings);
  if (gain.filter_gains.empty()) {
    gain.h2_norm = h2_norm(model, gain.L, noise, settings.state_scale);
  } else {
    const model::CornerVector& c_nom = gain.box.c_nom;
    gain.h2_norm = filtered_h2_norm(damping_model(model, car, c_nom), filter_gain_at(gain, model, c_nom),
                                    noise, settings.state_scale);
    if (settings.h2_at_vertices) {
      for (const DampingVertex& v : vertices)
        gain.h2_norm = std::max(
            gain.h2_norm, filtered_h2_norm(v, filter_gain_at(gain, model, v.c), noise, settings.state_scale));
    }
  }
  if (gain.method == DesignMethod::riccati) gain.gamma = gain.h2_norm;
  if (!(gain.h2_norm <= gain.gamma * (1.0 + 1e-6) + 1e-9)) {
    std::ostringstream s;
    s << "observer design: the Lyapunov H2 norm " << gain.h2_norm << " exceeds the LMI bound gamma "
      << gain.gamma;
    throw std::runtime_error(s.str());
  }
}

}  // namespace

ObserverGain design_observer(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                             const DesignSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  settings.validate();
  const AugmentedModel model = augment(discrete, settings.lambda);
  const DetectabilityReport report =
      check_detectability(model, settings.mu, settings.radius, settings.state_scale, noise_levels(settings));
  if (!report.detectable) throw std::invalid_argument("observer design refused: " + report.message);

  const std::vector<DampingVertex> vertices = damping_vertices(model, car);
  const bool vertex_lmi = settings.method == DesignMethod::lmi && settings.damping != DampingDesign::nominal;
  const ScaledModel scaled =
      vertex_lmi ? scale_filtered(model, car, vertices, settings) : scale(model, settings);
  ObserverGain gain = design_record(car, model, settings, damping_box(car));
  const bool by_lmi =
      settings.method == DesignMethod::lmi && design_by_lmi(gain, model, scaled, settings, vertex_lmi);
  if (!by_lmi) {
    gain.L = to_physical(scaled, solve_riccati_gain(scale(model, settings), settings.mu, settings.radius,
                                                    settings.riccati_weight));
    gain.method = DesignMethod::riccati;
    if (gain.solver_status.empty()) gain.solver_status = "Riccati (doubling): converged";
  }
  // Independent checks.
  check_nominal_poles(gain, model, settings);
  check_damping(gain, model, car, vertices, settings);
  check_h2_norm(gain, model, car, vertices, settings);
  gain.design_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return gain;
}

ObserverGain design_observer(const model::FullCarModel& car, double ts, model::MeasurementSet set,
                             const DesignSettings& settings) {
  return design_observer(car, model::discretise(car, ts, set), settings);
}

}  // namespace semiactive::observer_design
