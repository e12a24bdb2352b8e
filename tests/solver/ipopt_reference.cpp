#include "ipopt_reference.hpp"

#include <algorithm>
#include <cmath>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace semiactive::solver::testing {
namespace {

using Ipopt::Index;
using Ipopt::Number;

/// Variables z = [x_0 .. x_N, u_0 .. u_{N-1}], x_0 fixed by equal bounds; constraints: the dynamics, then the
/// general rows lg_k <= C_k x_k + D_k u_k <= ug_k of each stage (k = 0..N).
class OcpNlp : public Ipopt::TNLP {
 public:
  OcpNlp(const OcpQp& qp, IpoptResult& result) : qp_(qp), res_(result) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>((N() + 1) * nx() + N() * nu());
    m = static_cast<Index>(N() * nx() + N() * ng() + ngN());
    nnz_jac = static_cast<Index>(N() * nx() * (nx() + nu() + 1) + N() * ng() * (nx() + nu()) + ngN() * nx());
    nnz_h =
        static_cast<Index>((N() + 1) * nx() * (nx() + 1) / 2 + N() * (nu() * (nu() + 1) / 2 + nu() * nx()));
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    const double inf = 1e20;
    auto clip = [inf](double v) { return std::isfinite(v) ? v : (v > 0 ? inf : -inf); };
    for (long k = 0; k <= N(); ++k)
      for (long i = 0; i < nx(); ++i) {
        xl[X(k, i)] = k == 0 ? qp_.x0[i] : clip(qp_.lbx[k][i]);
        xu[X(k, i)] = k == 0 ? qp_.x0[i] : clip(qp_.ubx[k][i]);
      }
    for (long k = 0; k < N(); ++k)
      for (long i = 0; i < nu(); ++i) {
        xl[U(k, i)] = clip(qp_.lbu[k][i]);
        xu[U(k, i)] = clip(qp_.ubu[k][i]);
      }
    for (Index j = 0; j < m; ++j) gl[j] = gu[j] = 0.0;
    for (long k = 0; k <= N(); ++k)
      for (long i = 0; i < rows(k); ++i) {
        gl[G(k, i)] = clip(qp_.lg[k][i]);
        gu[G(k, i)] = clip(qp_.ug[k][i]);
      }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i) z[i] = 0.0;
    for (long i = 0; i < nx(); ++i) z[X(0, i)] = qp_.x0[i];
    return true;
  }
  bool eval_f(Index, const Number* z, bool, Number& f) override {
    f = 0.0;
    for (long k = 0; k <= N(); ++k) {
      for (long i = 0; i < nx(); ++i) {
        f += qp_.q[k][i] * z[X(k, i)];
        for (long j = 0; j < nx(); ++j) f += 0.5 * z[X(k, i)] * qp_.Q[k](i, j) * z[X(k, j)];
      }
      if (k == N()) break;
      for (long i = 0; i < nu(); ++i) {
        f += qp_.r[k][i] * z[U(k, i)];
        for (long j = 0; j < nu(); ++j) f += 0.5 * z[U(k, i)] * qp_.R[k](i, j) * z[U(k, j)];
        for (long j = 0; j < nx(); ++j) f += z[U(k, i)] * qp_.S[k](i, j) * z[X(k, j)];
      }
    }
    return true;
  }
  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    for (Index i = 0; i < n; ++i) g[i] = 0.0;
    for (long k = 0; k <= N(); ++k) {
      for (long i = 0; i < nx(); ++i) {
        g[X(k, i)] += qp_.q[k][i];
        for (long j = 0; j < nx(); ++j) g[X(k, i)] += 0.5 * (qp_.Q[k](i, j) + qp_.Q[k](j, i)) * z[X(k, j)];
      }
      if (k == N()) break;
      for (long i = 0; i < nu(); ++i) {
        g[U(k, i)] += qp_.r[k][i];
        for (long j = 0; j < nu(); ++j) g[U(k, i)] += 0.5 * (qp_.R[k](i, j) + qp_.R[k](j, i)) * z[U(k, j)];
        for (long j = 0; j < nx(); ++j) {
          g[U(k, i)] += qp_.S[k](i, j) * z[X(k, j)];
          g[X(k, j)] += qp_.S[k](i, j) * z[U(k, i)];
        }
      }
    }
    return true;
  }
  bool eval_g(Index, const Number* z, bool, Index, Number* c) override {
    for (long k = 0; k < N(); ++k)
      for (long i = 0; i < nx(); ++i) {
        double v = qp_.b[k][i] - z[X(k + 1, i)];
        for (long j = 0; j < nx(); ++j) v += qp_.A[k](i, j) * z[X(k, j)];
        for (long j = 0; j < nu(); ++j) v += qp_.B[k](i, j) * z[U(k, j)];
        c[k * nx() + i] = v;
      }
    for (long k = 0; k <= N(); ++k)
      for (long i = 0; i < rows(k); ++i) {
        double v = 0.0;
        for (long j = 0; j < nx(); ++j) v += qp_.C[k](i, j) * z[X(k, j)];
        if (k < N())
          for (long j = 0; j < nu(); ++j) v += qp_.D[k](i, j) * z[U(k, j)];
        c[G(k, i)] = v;
      }
    return true;
  }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* row, Index* col, Number* val) override {
    Index e = 0;
    for (long k = 0; k < N(); ++k)
      for (long i = 0; i < nx(); ++i) {
        const auto r = static_cast<Index>(k * nx() + i);
        for (long j = 0; j < nx(); ++j, ++e) {
          if (val)
            val[e] = qp_.A[k](i, j);
          else
            row[e] = r, col[e] = X(k, j);
        }
        for (long j = 0; j < nu(); ++j, ++e) {
          if (val)
            val[e] = qp_.B[k](i, j);
          else
            row[e] = r, col[e] = U(k, j);
        }
        if (val)
          val[e] = -1.0;
        else
          row[e] = r, col[e] = X(k + 1, i);
        ++e;
      }
    for (long k = 0; k <= N(); ++k)
      for (long i = 0; i < rows(k); ++i) {
        for (long j = 0; j < nx(); ++j, ++e) {
          if (val)
            val[e] = qp_.C[k](i, j);
          else
            row[e] = G(k, i), col[e] = X(k, j);
        }
        if (k == N()) continue;
        for (long j = 0; j < nu(); ++j, ++e) {
          if (val)
            val[e] = qp_.D[k](i, j);
          else
            row[e] = G(k, i), col[e] = U(k, j);
        }
      }
    return true;
  }
  bool eval_h(Index, const Number*, bool, Number sigma, Index, const Number*, bool, Index, Index* row,
              Index* col, Number* val) override {
    Index e = 0;
    for (long k = 0; k <= N(); ++k) {
      for (long i = 0; i < nx(); ++i)
        for (long j = 0; j <= i; ++j, ++e) {
          if (val)
            val[e] = sigma * 0.5 * (qp_.Q[k](i, j) + qp_.Q[k](j, i));
          else
            row[e] = X(k, i), col[e] = X(k, j);
        }
      if (k == N()) break;
      for (long i = 0; i < nu(); ++i) {
        for (long j = 0; j <= i; ++j, ++e) {
          if (val)
            val[e] = sigma * 0.5 * (qp_.R[k](i, j) + qp_.R[k](j, i));
          else
            row[e] = U(k, i), col[e] = U(k, j);
        }
        for (long j = 0; j < nx(); ++j, ++e) {
          if (val)
            val[e] = sigma * qp_.S[k](i, j);
          else
            row[e] = U(k, i), col[e] = X(k, j);
        }
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* z, const Number* zl,
                         const Number* zu, Index, const Number*, const Number* lambda, Number f,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    res_.success = status == Ipopt::SUCCESS;
    res_.infeasible = status == Ipopt::LOCAL_INFEASIBILITY;
    res_.objective = f;
    auto& s = res_.solution;
    for (long k = 0; k <= N(); ++k)
      for (long i = 0; i < nx(); ++i) {
        s.x[k][i] = z[X(k, i)];
        s.lam_lbx[k][i] = k == 0 ? 0.0 : zl[X(k, i)];
        s.lam_ubx[k][i] = k == 0 ? 0.0 : zu[X(k, i)];
      }
    for (long k = 0; k < N(); ++k) {
      for (long i = 0; i < nu(); ++i) {
        s.u[k][i] = z[U(k, i)];
        s.lam_lbu[k][i] = zl[U(k, i)];
        s.lam_ubu[k][i] = zu[U(k, i)];
      }
      for (long i = 0; i < nx(); ++i) s.pi[k][i] = lambda[k * nx() + i];
    }
    // IPOPT's L = f + lambda'g: an active upper side has lambda > 0, an active lower side lambda < 0.
    for (long k = 0; k <= N(); ++k)
      for (long i = 0; i < rows(k); ++i) {
        s.lam_ug[k][i] = std::max(lambda[G(k, i)], 0.0);
        s.lam_lg[k][i] = std::max(-lambda[G(k, i)], 0.0);
      }
    s.has_duals = true;
  }

 private:
  long N() const { return static_cast<long>(qp_.dims.N); }
  long nx() const { return static_cast<long>(qp_.dims.nx); }
  long nu() const { return static_cast<long>(qp_.dims.nu); }
  long ng() const { return static_cast<long>(qp_.dims.ng); }
  long ngN() const { return static_cast<long>(qp_.dims.ng_terminal); }
  long rows(long k) const { return k < N() ? ng() : ngN(); }
  Index G(long k, long i) const { return static_cast<Index>(N() * nx() + k * ng() + i); }
  Index X(long k, long i) const { return static_cast<Index>(k * nx() + i); }
  Index U(long k, long i) const { return static_cast<Index>((N() + 1) * nx() + k * nu() + i); }
  const OcpQp& qp_;
  IpoptResult& res_;
};

}  // namespace

IpoptResult solve_with_ipopt(const OcpQp& qp) {
  IpoptResult result(qp.dims);
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new OcpNlp(qp, result);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", 1e-12);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetStringValue("mehrotra_algorithm", "yes");
  app->Options()->SetIntegerValue("max_iter", 500);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return result;
  app->OptimizeTNLP(nlp);
  return result;
}

}  // namespace semiactive::solver::testing
