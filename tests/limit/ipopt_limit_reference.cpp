#include "ipopt_limit_reference.hpp"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace semiactive::limit::testing {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class LimitNlp : public Ipopt::TNLP {
 public:
  LimitNlp(const LimitPlant& plant, const LimitObjective& objective,
           const std::vector<model::CornerVector>& start, IpoptLimit& out)
      : plant_(plant),
        start_(start),
        objective_(objective),
        out_(out),
        u_(start.size()),
        range_(plant.bounds().c_max - plant.bounds().c_min),
        scale_(1.0 / simulate(plant, objective, start).cost) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = static_cast<Index>(kCommands * start_.size());
    m = nnz_jac = nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index, Number*, Number*) override {
    // The variables are the commands scaled to [0, 1] over the damping range, the objective J / J(start).
    for (Index i = 0; i < n; ++i) {
      xl[i] = 0.0;
      xu[i] = 1.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool, Number* z, bool, Number*, Number*, Index, bool, Number*) override {
    for (Index i = 0; i < n; ++i)
      z[i] =
          (start_[static_cast<std::size_t>(i / kCommands)](i % kCommands) - plant_.bounds().c_min) / range_;
    return true;
  }
  bool eval_f(Index, const Number* z, bool, Number& f) override {
    f = scale_ * simulate(plant_, objective_, commands(z)).cost;
    return true;
  }
  bool eval_grad_f(Index n, const Number* z, bool, Number* g) override {
    const std::vector<model::CornerVector> grad = objective_gradient(plant_, objective_, commands(z));
    for (Index i = 0; i < n; ++i)
      g[i] = scale_ * range_ * grad[static_cast<std::size_t>(i / kCommands)](i % kCommands);
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* z, const Number*, const Number*,
                         Index, const Number*, const Number*, Number f, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    out_.commands = commands(z);
    out_.cost = f / scale_;
    out_.status = static_cast<int>(status);
    out_.solved = status == Ipopt::SUCCESS;
  }

 private:
  const std::vector<model::CornerVector>& commands(const Number* z) {
    for (std::size_t k = 0; k < u_.size(); ++k)
      for (int c = 0; c < kCommands; ++c)
        u_[k](c) = plant_.bounds().c_min + range_ * z[k * kCommands + static_cast<std::size_t>(c)];
    return u_;
  }
  const LimitPlant& plant_;
  const std::vector<model::CornerVector>& start_;
  const LimitObjective& objective_;
  IpoptLimit& out_;
  std::vector<model::CornerVector> u_;
  double range_, scale_;
};

}  // namespace

IpoptLimit solve_limit_with_ipopt(const LimitPlant& plant, const LimitObjective& objective,
                                  const std::vector<model::CornerVector>& start) {
  IpoptLimit out;
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new LimitNlp(plant, objective, start, out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("limited_memory_max_history", 50);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetIntegerValue("max_iter", 3000);
  if (app->Initialize() != Ipopt::Solve_Succeeded) return out;
  app->OptimizeTNLP(nlp);
  return out;
}

}  // namespace semiactive::limit::testing
