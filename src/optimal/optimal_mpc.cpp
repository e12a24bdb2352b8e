#include "semiactive/optimal/optimal_mpc.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>

#include "semiactive/model/damping_bounds.hpp"
#include "semiactive/model/sampled_data_cost.hpp"

#if SEMIACTIVE_WITH_IPOPT
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>
#pragma GCC diagnostic pop

namespace semiactive::optimal {

using control::AccelerationCost;
using control::Controller;
using control::ControllerInput;
using control::DampingCommand;
using control::MpcCostSettings;
using model::DampingBounds;

namespace {

using Ipopt::Index;
using Ipopt::Number;
constexpr double kRateEpsilon = 1e-4;  // |rho_0| below this [m/s]: the damping is undetermined, nominal

/// The NLP in the forces F (4N): minimise 1/2 F'HF + g'F subject to the bilinear constraints at
/// j = 1..N-1 (j = 0 is a box on F_0). rho(F) = r0 + L F (4N), L strictly block lower triangular.
class DissipativeNlp final : public Ipopt::TNLP {
 public:
  int n = 0;  // 4N
  double c_min = 0.0, c_max = 0.0;
  Eigen::MatrixXd H, L;  // n x n
  Eigen::VectorXd g, r0, start, result;
  Eigen::MatrixXd hess;  // scratch n x n
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;

  int constraints() const { return 2 * (n - 4); }

  bool get_nlp_info(Index& nv, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    nv = n;
    m = constraints();
    nnz_jac = 0;
    for (int row = 4; row < n; ++row) nnz_jac += 2 * (4 * (row / 4) + 1);
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = -2e19;
      xu[i] = 2e19;
    }
    for (int c = 0; c < 4; ++c) {  // c_min rho0^2 <= F rho0 <= c_max rho0^2, rho0 known
      const double a = c_min * r0(c), b = c_max * r0(c);
      xl[c] = std::min(a, b);
      xu[c] = std::max(a, b);
    }
    for (int i = 0; i < m; i += 2) {
      gl[i] = 0.0;  // F rho - c_min rho^2 >= 0
      gu[i] = 2e19;
      gl[i + 1] = -2e19;  // F rho - c_max rho^2 <= 0
      gu[i + 1] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    for (int i = 0; i < n; ++i) x[i] = start(i);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    const Eigen::Map<const Eigen::VectorXd> F(x, n);
    f = 0.5 * F.dot(H * F) + g.dot(F);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    const Eigen::Map<const Eigen::VectorXd> F(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = H * F + g;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* out) override {
    const Eigen::Map<const Eigen::VectorXd> F(x, n);
    const Eigen::VectorXd rho = r0 + L * F;
    for (int row = 4; row < n; ++row) {
      const double fr = F(row) * rho(row), rr = rho(row) * rho(row);
      out[2 * (row - 4)] = fr - c_min * rr;
      out[2 * (row - 4) + 1] = fr - c_max * rr;
    }
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* irow, Index* jcol,
                  Number* values) override {
    int e = 0;
    if (values == nullptr) {
      for (int row = 4; row < n; ++row) {
        for (int k = 0; k < 2; ++k) {
          const int i = 2 * (row - 4) + k;
          for (int col = 0; col < 4 * (row / 4); ++col, ++e) irow[e] = i, jcol[e] = col;
          irow[e] = i, jcol[e] = row, ++e;
        }
      }
      return true;
    }
    const Eigen::Map<const Eigen::VectorXd> F(x, n);
    const Eigen::VectorXd rho = r0 + L * F;
    for (int row = 4; row < n; ++row) {
      for (int k = 0; k < 2; ++k) {
        const double a = k == 0 ? c_min : c_max;
        const double s = F(row) - 2.0 * a * rho(row);  // d/d rho
        for (int col = 0; col < 4 * (row / 4); ++col) values[e++] = s * L(row, col);
        values[e++] = rho(row);  // d/dF_row (L(row,row) = 0)
      }
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index,
              Index* irow, Index* jcol, Number* values) override {
    if (values == nullptr) {
      int e = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j <= i; ++j, ++e) irow[e] = i, jcol[e] = j;
      return true;
    }
    (void)x;
    hess = sigma * H;
    // g = F_r rho_r - a rho_r^2, rho_r = r0 + l'F: Hessian e l' + l e' - 2 a l l'.
    for (int row = 4; row < n; ++row) {
      const double l0 = lambda[2 * (row - 4)], l1 = lambda[2 * (row - 4) + 1];
      const double w = l0 + l1, a2 = 2.0 * (l0 * c_min + l1 * c_max);
      const auto l = L.row(row);
      hess.row(row) += w * l;
      hess.col(row) += w * l.transpose();
      hess.noalias() -= a2 * l.transpose() * l;
    }
    int e = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) values[e++] = hess(i, j);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn s, Index, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status = s;
    result = Eigen::Map<const Eigen::VectorXd>(x, n);
  }
};

}  // namespace

struct OptimalMpc::Impl {
  explicit Impl(OptimalMpcSettings s) : settings(std::move(s)) {}
  OptimalMpcSettings settings;
  const model::FullCarModel* car = nullptr;
  DampingBounds bounds;
  int n = 0;
  // Prediction with the total forces: rho = R0x x0 + R0w w + L F; cost gradient g = Gx x0 + Gw w.
  Eigen::MatrixXd r0x, r0w, gx, gw;
  model::StateMatrix ad0;
  model::InputMatrix b1d0, b2d0;
  Ipopt::SmartPtr<DissipativeNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Eigen::VectorXd forces;
  bool has_warm = false;
  int last_status = -1000, last_iterations = 0;
};

namespace {

/// The comfort term of a period on z = [x; F; w] (total damper forces F): rows G with G'G = the weighted
/// mean square of the heave acceleration over the period (integrated) or at its start (sampled).
Eigen::MatrixXd comfort_rows(const model::FullCarModel& car, double ts, const MpcCostSettings& s) {
  const int hv = model::state::velocity + model::state::heave;
  Eigen::RowVectorXd h(model::kStates + 8);
  h << car.undamped_A().row(hv), car.B2().row(hv), car.B1().row(hv);
  Eigen::MatrixXd comfort;
  if (s.acceleration_cost == AccelerationCost::integrated) {
    Eigen::MatrixXd held(model::kStates, 8);
    held << car.B2(), car.B1();
    comfort = model::period_mean_square(car.undamped_A(), held, h, ts);
  } else {
    comfort = h.transpose() * h;
  }
  return std::sqrt(s.heave_acceleration_weight) / s.heave_acceleration_max * model::psd_factor(comfort);
}

/// The weighted roll, heave, pitch and the four suspension travels of a state: the position terms of the
/// cost.
using PositionRows = Eigen::Matrix<double, 7, model::kStates>;
PositionRows position_rows(const model::FullCarModel& car, const MpcCostSettings& s) {
  PositionRows p = PositionRows::Zero();
  p(0, model::state::roll) = std::sqrt(s.roll_weight) / s.roll_max;
  p(1, model::state::heave) = std::sqrt(s.heave_weight) / s.heave_max;
  p(2, model::state::pitch) = std::sqrt(s.pitch_weight) / s.pitch_max;
  p.bottomLeftCorner<4, model::kPositions>() =
      std::sqrt(s.travel_weight) / s.travel_max * car.deflection_map();
  return p;
}

/// IPOPT, silent, with the settings' tolerance and iteration limit.
Ipopt::SmartPtr<Ipopt::IpoptApplication> start_ipopt(const OptimalMpcSettings& settings) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("optimal-mpc: IPOPT did not start");
  return app;
}

}  // namespace

OptimalMpc::OptimalMpc(const model::FullCarModel& car, const model::DiscreteModel& discrete,
                       OptimalMpcSettings settings)
    : impl_(std::make_unique<Impl>(settings)) {
  Impl& m = *impl_;
  validate(settings.cost);
  m.car = &car;
  m.bounds = DampingBounds::of(car.parameters());
  const MpcCostSettings& s = settings.cost;
  const int N = s.horizon, n = 4 * N;
  m.n = n;

  // Undamped ZOH model with the road and the total damper forces as inputs.
  Eigen::MatrixXd b(model::kStates, 8), ad, bd;
  b << car.B1(), car.B2();
  model::zero_order_hold(car.undamped_A(), b, discrete.ts, ad, bd);
  m.ad0 = ad;
  m.b1d0 = bd.leftCols(4);
  m.b2d0 = bd.rightCols(4);

  const Eigen::MatrixXd g = comfort_rows(car, discrete.ts, s);
  const int nc = static_cast<int>(g.rows());
  const auto ca = g.leftCols(model::kStates), da = g.middleCols(model::kStates, 4), dw = g.rightCols(4);
  const PositionRows p = position_rows(car, s);
  Eigen::Matrix<double, 4, model::kStates> ev = Eigen::Matrix<double, 4, model::kStates>::Zero();
  ev.rightCols<model::kPositions>() = car.deflection_map();
  const double range = m.bounds.c_max - m.bounds.c_min;
  const double su = std::sqrt(s.input_weight) / range / settings.reference_deflection_rate;

  const int per_stage = nc + 11, rows = per_stage * N;
  Eigen::MatrixXd zx = Eigen::MatrixXd::Zero(rows, model::kStates), zf = Eigen::MatrixXd::Zero(rows, n),
                  zw = Eigen::MatrixXd::Zero(rows, 4), L = Eigen::MatrixXd::Zero(n, n);
  m.r0x.setZero(n, model::kStates);
  m.r0w.setZero(n, 4);
  Eigen::MatrixXd xx = Eigen::MatrixXd::Identity(model::kStates, model::kStates),
                  xf = Eigen::MatrixXd::Zero(model::kStates, n),
                  xw = Eigen::MatrixXd::Zero(model::kStates, 4);
  for (int j = 0; j < N; ++j) {
    const int r = per_stage * j;
    // deflection rates at j
    m.r0x.middleRows(4 * j, 4) = ev * xx;
    m.r0w.middleRows(4 * j, 4) = ev * xw;
    L.middleRows(4 * j, 4) = ev * xf;
    // heave acceleration over j -> j+1
    zx.middleRows(r, nc) = ca * xx;
    zf.middleRows(r, nc) = ca * xf;
    zf.block(r, 4 * j, nc, 4) += da;
    zw.middleRows(r, nc) = ca * xw + dw;
    // input term su (F_j - c_nom rho_j)
    const Eigen::Matrix4d cn = m.bounds.nominal.asDiagonal();
    zx.middleRows(r + nc, 4) = -su * cn * m.r0x.middleRows(4 * j, 4);
    zw.middleRows(r + nc, 4) = -su * cn * m.r0w.middleRows(4 * j, 4);
    zf.middleRows(r + nc, 4) = -su * cn * L.middleRows(4 * j, 4);
    zf.block(r + nc, 4 * j, 4, 4) += su * Eigen::Matrix4d::Identity();
    // propagate, then the positions at j+1
    xx = m.ad0 * xx;
    xf = m.ad0 * xf;
    xf.middleCols(4 * j, 4) += m.b2d0;
    xw = m.ad0 * xw + m.b1d0;
    zx.middleRows(r + nc + 4, 7) = p * xx;
    zf.middleRows(r + nc + 4, 7) = p * xf;
    zw.middleRows(r + nc + 4, 7) = p * xw;
  }
  m.gx = 2.0 * zf.transpose() * zx;
  m.gw = 2.0 * zf.transpose() * zw;

  m.nlp = new DissipativeNlp();
  m.nlp->n = n;
  m.nlp->c_min = m.bounds.c_min;
  m.nlp->c_max = m.bounds.c_max;
  m.nlp->H = 2.0 * zf.transpose() * zf;
  m.nlp->L = L;
  m.nlp->g.setZero(n);
  m.nlp->r0.setZero(n);
  m.nlp->start.setZero(n);
  m.nlp->result.setZero(n);
  m.forces.setZero(n);

  m.app = start_ipopt(settings);
}

OptimalMpc::~OptimalMpc() = default;

void OptimalMpc::reset() {
  impl_->has_warm = false;
}

DampingCommand OptimalMpc::compute(const ControllerInput& input) noexcept {
  Impl& m = *impl_;
  DampingCommand command;
  command.damping = m.bounds.nominal;
  command.fallback = true;
  try {
    const model::CornerVector w = input.road != nullptr ? *input.road : model::CornerVector::Zero();
    if (input.state == nullptr || !input.state->allFinite() || !w.allFinite()) {
      m.has_warm = false;
      return command;
    }
    const model::StateVector& x = *input.state;
    DissipativeNlp& nlp = *m.nlp;
    nlp.r0 = m.r0x * x + m.r0w * w;
    nlp.g = m.gx * x + m.gw * w;
    auto cold_start = [&] {  // the passive car's forces along its own prediction
      model::StateVector xp = x;
      for (int j = 0; j < m.n / 4; ++j) {
        const model::CornerVector f = m.bounds.nominal.cwiseProduct(m.car->deflection_rate(xp));
        nlp.start.segment<4>(4 * j) = f;
        xp = m.ad0 * xp + m.b1d0 * w + m.b2d0 * f;
      }
    };
    auto succeeded = [](Ipopt::ApplicationReturnStatus st) {
      return st == Ipopt::Solve_Succeeded || st == Ipopt::Solved_To_Acceptable_Level;
    };
    if (m.has_warm) {  // previous forces shifted by one step, last one repeated
      nlp.start.head(m.n - 4) = m.forces.tail(m.n - 4);
      nlp.start.tail(4) = m.forces.tail(4);
    } else {
      cold_start();
    }
    Ipopt::ApplicationReturnStatus status = m.app->OptimizeTNLP(m.nlp);
    if (!succeeded(status) && m.has_warm) {  // a stale warm start can strand IPOPT: retry from passive
      cold_start();
      status = m.app->OptimizeTNLP(m.nlp);
    }
    m.last_status = static_cast<int>(status);
    const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = m.app->Statistics();
    m.last_iterations = IsValid(stats) ? stats->IterationCount() : 0;
    command.solver_iterations = m.last_iterations;
    if (!succeeded(status) || !nlp.result.allFinite()) {
      m.has_warm = false;
      return command;
    }
    m.forces = nlp.result;
    m.has_warm = true;
    for (int c = 0; c < 4; ++c) {
      const double rho0 = nlp.r0(c);
      command.damping(c) = std::fabs(rho0) < kRateEpsilon ? m.bounds.nominal(c) : m.forces(c) / rho0;
    }
    command.fallback = !m.bounds.clamp(command.damping);
  } catch (...) {
    m.has_warm = false;
    command.damping = m.bounds.nominal;
    command.fallback = true;
  }
  return command;
}

const Eigen::VectorXd& OptimalMpc::forces() const noexcept {
  return impl_->forces;
}

Eigen::VectorXd OptimalMpc::predicted_deflection_rates() const {
  return impl_->nlp->r0 + impl_->nlp->L * impl_->forces;
}

double OptimalMpc::max_dissipativity_violation() const {
  const Eigen::VectorXd rho = predicted_deflection_rates();
  const Eigen::VectorXd& f = impl_->forces;
  double v = 0.0;
  for (int i = 0; i < impl_->n; ++i) {
    const double fr = f(i) * rho(i), rr = rho(i) * rho(i);
    v = std::max({v, impl_->bounds.c_min * rr - fr, fr - impl_->bounds.c_max * rr});
  }
  return v;
}

int OptimalMpc::last_status() const noexcept {
  return impl_->last_status;
}
int OptimalMpc::last_iterations() const noexcept {
  return impl_->last_iterations;
}

std::unique_ptr<Controller> make_optimal_mpc(const model::FullCarModel& car,
                                             const model::DiscreteModel& discrete,
                                             OptimalMpcSettings settings) {
  return std::make_unique<OptimalMpc>(car, discrete, std::move(settings));
}

bool optimal_mpc_available() noexcept {
  return true;
}

}  // namespace semiactive::optimal

#else  // built without IPOPT

namespace semiactive::optimal {

bool optimal_mpc_available() noexcept {
  return false;
}

std::unique_ptr<control::Controller> make_optimal_mpc(const model::FullCarModel&, const model::DiscreteModel&,
                                                      OptimalMpcSettings) {
  throw std::runtime_error(
      "optimal-mpc needs IPOPT: semiactive was configured without it (SEMIACTIVE_WITH_IPOPT=OFF or IPOPT not "
      "found; Debian coinor-libipopt-dev)");
}

}  // namespace semiactive::optimal

#endif

namespace semiactive::optimal {

void read_optimal_mpc_settings(io::TomlTable* t, OptimalMpcSettings& s) {
  if (t == nullptr) return;
  const std::int64_t iterations = t->integer_or("max_iterations", s.max_iterations);
  if (iterations < 1 || iterations > 100000) t->fail("max_iterations", "must be an integer in [1, 100000]");
  s.max_iterations = static_cast<int>(iterations);
  s.tolerance = t->number_or("tolerance", s.tolerance);
  if (!(s.tolerance > 0.0 && std::isfinite(s.tolerance))) t->fail("tolerance", "must be a finite number > 0");
  s.reference_deflection_rate = t->number_or("reference_deflection_rate", s.reference_deflection_rate);
  if (!(s.reference_deflection_rate > 0.0 && std::isfinite(s.reference_deflection_rate)))
    t->fail("reference_deflection_rate", "must be a finite number > 0 [m/s]");
}

}  // namespace semiactive::optimal
