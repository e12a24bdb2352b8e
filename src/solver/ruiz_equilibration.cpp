#include "ruiz_equilibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace semiactive::solver::detail {
namespace {

using Eigen::Index;

bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return std::memcmp(a.data(), b.data(), static_cast<std::size_t>(a.size()) * sizeof(double)) == 0;
}

/// Element-wise largest magnitude over matrices[first..last) into m (consecutive equal matrices read once).
void largest_magnitudes(Eigen::MatrixXd& m, const std::vector<Eigen::MatrixXd>& matrices, std::size_t first,
                        std::size_t last) {
  m.setZero();
  for (std::size_t k = first; k < last; ++k)
    if (k == first || !same_bits(matrices[k], matrices[k - 1])) m = m.cwiseMax(matrices[k].cwiseAbs());
}

/// 1/sqrt(norm), each pass moving a scale by at most 1e4 either way; a zero column or row (a variable or an
/// equation nothing touches) keeps its scale.
double equilibrating_factor(double norm) {
  return norm > 0 ? 1.0 / std::sqrt(std::clamp(norm, 1e-8, 1e8)) : 1.0;
}

double nearest_power_of_two(double v) {
  return std::exp2(std::round(std::log2(v)));
}

/// Largest bound magnitude of each entry over the stages where it is bounded on both sides, 0 if never.
void box_sizes(Eigen::VectorXd& size, const std::vector<Eigen::VectorXd>& lb,
               const std::vector<Eigen::VectorXd>& ub, std::size_t first) {
  constexpr double kHuge = 1e15;
  size.setZero();
  for (std::size_t k = first; k < lb.size(); ++k)
    for (Index i = 0; i < size.size(); ++i) {
      const double l = std::abs(lb[k][i]), u = std::abs(ub[k][i]);
      if (l < kHuge && u < kHuge) size[i] = std::max({size[i], l, u});
    }
  for (Index i = 0; i < size.size(); ++i)
    if (size[i] > 0) size[i] = nearest_power_of_two(size[i]);
}

}  // namespace

RuizEquilibration::RuizEquilibration(Index nx, Index nu)
    : dx_(Eigen::VectorXd::Ones(nx)),
      du_(Eigen::VectorXd::Ones(nu)),
      e_(Eigen::VectorXd::Ones(nx)),
      bound_x_(Eigen::VectorXd::Zero(nx)),
      bound_u_(Eigen::VectorXd::Zero(nu)),
      bound_x_next_(nx),
      bound_u_next_(nu),
      absQ_(nx, nx),
      absS_(nu, nx),
      absR_(nu, nu),
      absA_(nx, nx),
      absB_(nx, nu),
      col_x_(nx),
      col_u_(nu),
      row_(nx),
      hess_x_(nx),
      hess_u_(nu) {}

bool RuizEquilibration::update_bound_scales(const OcpQp& p) noexcept {
  box_sizes(bound_x_next_, p.lbx, p.ubx, 1);
  box_sizes(bound_u_next_, p.lbu, p.ubu, 0);
  const bool changed = bound_x_next_ != bound_x_ || bound_u_next_ != bound_u_;
  bound_x_.swap(bound_x_next_);
  bound_u_.swap(bound_u_next_);
  return changed;
}

void RuizEquilibration::set_identity() noexcept {
  dx_.setOnes();
  du_.setOnes();
  cost_ = 1.0;
  passes_ = 0;
}

// The free variables are x_1..x_N and u_0..u_{N-1}: Q_0, S_0 and A_0 multiply the fixed x_0 and only make
// constants.
void RuizEquilibration::gather(const OcpQp& p) noexcept {
  const auto N = static_cast<std::size_t>(p.dims.N);
  largest_magnitudes(absQ_, p.Q, 1, N + 1);
  largest_magnitudes(absR_, p.R, 0, N);
  largest_magnitudes(absB_, p.B, 0, N);
  largest_magnitudes(absA_, p.A, 1, N);
  largest_magnitudes(absS_, p.S, 1, N);
}

void RuizEquilibration::compute(const OcpQp& p) noexcept {
  gather(p);
  const Index nx = dx_.size(), nu = du_.size();
  for (Index i = 0; i < nx; ++i) dx_[i] = bound_x_[i] > 0 ? bound_x_[i] : 1.0;
  for (Index j = 0; j < nu; ++j) du_[j] = bound_u_[j] > 0 ? bound_u_[j] : 1.0;
  e_.setOnes();
  cost_ = 1.0;
  for (passes_ = 1; passes_ <= kMaxPasses; ++passes_) {
    // Hessian columns, then the objective scale that brings their mean norm to one.
    hess_x_.setZero();
    hess_u_.setZero();
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nx; ++i) hess_x_[j] = std::max(hess_x_[j], dx_[i] * absQ_(i, j));
    hess_x_ = hess_x_.cwiseProduct(dx_);
    for (Index j = 0; j < nu; ++j)
      for (Index i = 0; i < nu; ++i) hess_u_[j] = std::max(hess_u_[j], du_[i] * absR_(i, j));
    hess_u_ = hess_u_.cwiseProduct(du_);
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nu; ++i) {
        const double v = du_[i] * absS_(i, j) * dx_[j];
        hess_u_[i] = std::max(hess_u_[i], v);
        hess_x_[j] = std::max(hess_x_[j], v);
      }
    const double mean = (cost_ * (hess_x_.sum() + hess_u_.sum())) / static_cast<double>(nx + nu);
    const double gamma = equilibrating_factor(mean) * equilibrating_factor(mean);
    cost_ *= gamma;
    // Constraint columns and rows: e_i [A_k(i,:) dx, B_k(i,:) du, -dx_i].
    col_x_ = cost_ * hess_x_;
    col_u_ = cost_ * hess_u_;
    for (Index i = 0; i < nx; ++i) row_[i] = e_[i] * dx_[i];
    col_x_ = col_x_.cwiseMax(row_);
    for (Index j = 0; j < nu; ++j)
      for (Index i = 0; i < nx; ++i) {
        const double v = e_[i] * absB_(i, j) * du_[j];
        col_u_[j] = std::max(col_u_[j], v);
        row_[i] = std::max(row_[i], v);
      }
    for (Index j = 0; j < nx; ++j)
      for (Index i = 0; i < nx; ++i) {
        const double v = e_[i] * absA_(i, j) * dx_[j];
        col_x_[j] = std::max(col_x_[j], v);
        row_[i] = std::max(row_[i], v);
      }
    bool balanced = gamma <= kBalance && gamma >= 1.0 / kBalance;
    auto balance = [&balanced](Eigen::VectorXd& scale, const Eigen::VectorXd& norm,
                               const Eigen::VectorXd* held) {
      for (Index i = 0; i < scale.size(); ++i) {
        if (held && (*held)[i] > 0) continue;
        if (norm[i] > 0 && (norm[i] > kBalance || norm[i] < 1.0 / kBalance)) balanced = false;
        scale[i] *= equilibrating_factor(norm[i]);
      }
    };
    balance(dx_, col_x_, &bound_x_);
    balance(du_, col_u_, &bound_u_);
    balance(e_, row_, nullptr);
    if (balanced) break;
  }
  passes_ = std::min(passes_, kMaxPasses);
  // Balance leaves one degree of freedom (dx, du times t, e over t, cost over t^2). Held bound scales fix
  // it; without any, cost = 1 fixes it, so that the scales follow a change of units (the objective's units
  // do not change with those of the variables).
  if (bound_x_.maxCoeff() <= 0 && bound_u_.maxCoeff() <= 0) {
    const double t = std::sqrt(cost_);
    dx_ *= t;
    du_ *= t;
    cost_ = 1.0;
  }
  for (Index i = 0; i < nx; ++i) dx_[i] = nearest_power_of_two(dx_[i]);
  for (Index j = 0; j < nu; ++j) du_[j] = nearest_power_of_two(du_[j]);
  cost_ = nearest_power_of_two(cost_);
}

}  // namespace semiactive::solver::detail
