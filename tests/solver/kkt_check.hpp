#pragma once
/// KKT conditions of an OcpQp at a primal-dual solution (box bounds and general rows), in the caller's units,
/// checked directly.
#include <algorithm>
#include <cmath>

#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::solver::testing {

struct KktResiduals {
  double stationarity = 0.0;     ///< ||grad L||_inf / (1 + ||grad f||_inf)
  double primal = 0.0;           ///< max dynamics defect and bound violation
  double complementarity = 0.0;  ///< max lam * slack
  double dual_sign = 0.0;        ///< max(-lam)
};

inline KktResiduals kkt_residuals(const OcpQp& p, const OcpQpSolution& s) {
  KktResiduals res;
  const auto N = static_cast<std::size_t>(p.dims.N);
  double gnorm = 0.0, lnorm = 0.0;
  auto comp = [&res](const Eigen::VectorXd& z, const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                     const Eigen::VectorXd& ll, const Eigen::VectorXd& lu) {
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (std::isfinite(lb[i]))
        res.complementarity = std::max(res.complementarity, std::abs(ll[i] * (z[i] - lb[i])));
      else
        res.dual_sign = std::max(res.dual_sign, std::abs(ll[i]));
      if (std::isfinite(ub[i]))
        res.complementarity = std::max(res.complementarity, std::abs(lu[i] * (ub[i] - z[i])));
      else
        res.dual_sign = std::max(res.dual_sign, std::abs(lu[i]));
      res.dual_sign = std::max({res.dual_sign, -ll[i], -lu[i]});
    }
  };
  for (std::size_t k = 0; k < N; ++k) {
    const Eigen::VectorXd gu = p.R[k] * s.u[k] + p.S[k] * s.x[k] + p.r[k];
    const Eigen::VectorXd lu = gu + p.B[k].transpose() * s.pi[k] - s.lam_lbu[k] + s.lam_ubu[k] +
                               p.D[k].transpose() * (s.lam_ug[k] - s.lam_lg[k]);
    gnorm = std::max(gnorm, gu.lpNorm<Eigen::Infinity>());
    lnorm = std::max(lnorm, lu.lpNorm<Eigen::Infinity>());
    comp(s.u[k], p.lbu[k], p.ubu[k], s.lam_lbu[k], s.lam_ubu[k]);
  }
  for (std::size_t k = 1; k <= N; ++k) {
    Eigen::VectorXd gx = p.Q[k] * s.x[k] + p.q[k];
    if (k < N) gx += p.S[k].transpose() * s.u[k];
    Eigen::VectorXd lx =
        gx - s.pi[k - 1] - s.lam_lbx[k] + s.lam_ubx[k] + p.C[k].transpose() * (s.lam_ug[k] - s.lam_lg[k]);
    if (k < N) lx += p.A[k].transpose() * s.pi[k];
    gnorm = std::max(gnorm, gx.lpNorm<Eigen::Infinity>());
    lnorm = std::max(lnorm, lx.lpNorm<Eigen::Infinity>());
    comp(s.x[k], p.lbx[k], p.ubx[k], s.lam_lbx[k], s.lam_ubx[k]);
  }
  // General rows g_k = C_k x_k + D_k u_k: complementarity with their multipliers.
  for (std::size_t k = 0; k <= N; ++k) {
    Eigen::VectorXd g = p.C[k] * s.x[k];
    if (k < N) g += p.D[k] * s.u[k];
    comp(g, p.lg[k], p.ug[k], s.lam_lg[k], s.lam_ug[k]);
  }
  res.stationarity = lnorm / (1.0 + gnorm);
  res.primal = std::max(max_dynamics_residual(p, s), max_bound_violation(p, s));
  return res;
}

}  // namespace semiactive::solver::testing
