/// FMPC against IPOPT on the generated corpus (ocp_qp_corpus.hpp): no false `solved`, and every `solved`
/// has IPOPT's optimum to 1e-6 relative with no bound violated beyond 1e-8. The ctest runs the first
/// kDefaultProblems problems; SEMIACTIVE_QP_CORPUS=<count> runs the first <count> (scripts/fmpc-corpus.sh
/// runs the whole corpus) and prints the figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "ipopt_reference.hpp"
#include "kkt_check.hpp"
#include "ocp_qp_corpus.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::solver {
namespace {

constexpr unsigned kDefaultProblems = 120;
constexpr unsigned kCorpusSize = 1200;

unsigned corpus_count() {
  const char* env = std::getenv("SEMIACTIVE_QP_CORPUS");
  if (!env) return kDefaultProblems;
  const long n = std::strtol(env, nullptr, 10);
  return n > 0 ? static_cast<unsigned>(n) : kCorpusSize;
}

/// Largest dynamics defect relative to the size of the trajectory and of b.
double relative_dynamics_residual(const OcpQp& qp, const OcpQpSolution& s) {
  double size = qp.x0.lpNorm<Eigen::Infinity>();
  for (std::size_t k = 0; k < s.u.size(); ++k)
    size = std::max({size, s.x[k + 1].lpNorm<Eigen::Infinity>(), qp.b[k].lpNorm<Eigen::Infinity>()});
  return max_dynamics_residual(qp, s) / std::max(size, 1e-300);
}

/// Kinds of problem: box bounds only or with general rows, feasible or infeasible by construction.
std::string kind_of(const testing::CorpusProblem& c) {
  return std::string(c.general ? "general rows" : "box only") +
         (c.infeasible ? ", infeasible" : ", feasible");
}

struct Tally {
  std::map<std::string, std::map<std::string, int>> statuses;  // by kind of problem
  std::map<std::string, double>
      worst_gap;  // largest |f - f*| / |f*| over the problems called solved, by kind
  int false_solved = 0, solved = 0;
};

TEST(FmpcCorpus, SolvedOnlyWhenIpoptAgreesAndNeverOnInfeasibleProblems) {
  const unsigned count = corpus_count();
  Tally accurate, real_time;
  int reference_failures = 0, infeasible_problems = 0;
  std::map<std::string, int> problems;  // by kind
  for (unsigned index = 0; index < count; ++index) {
    const testing::CorpusProblem c = testing::corpus_problem(index);
    const OcpQp& qp = c.qp;
    ASSERT_NO_THROW(validate(qp)) << "problem " << index << ": " << c.traits;
    const auto ref = testing::solve_with_ipopt(qp);
    infeasible_problems += c.infeasible;
    problems[kind_of(c)] += 1;
    if (!c.infeasible && !ref.success) {
      ++reference_failures;  // nothing to compare with; the solver's own KKT check below still applies
    }
    for (const bool accurate_mode : {true, false}) {
      Tally& tally = accurate_mode ? accurate : real_time;
      FmpcSolver solver(qp.dims, accurate_mode ? FmpcSettings::accurate() : FmpcSettings::real_time());
      const FmpcInfo info = solver.solve(qp);
      const std::string status(to_string(info.status));
      tally.statuses[kind_of(c)][status] += 1;
      ASSERT_TRUE(has_solution(info.status)) << "problem " << index << ": " << c.traits;
      EXPECT_TRUE(std::isfinite(info.objective));
      if (info.status != SolverStatus::solved) continue;
      ++tally.solved;
      const OcpQpSolution& s = solver.solution();
      bool wrong = c.infeasible || ref.infeasible;
      wrong = wrong || max_bound_violation(qp, s) > 1e-8 || relative_dynamics_residual(qp, s) > 1e-6;
      if (ref.success) {
        const double gap = (info.objective - ref.objective) / std::max(std::abs(ref.objective), 1e-300);
        double& worst = tally.worst_gap[kind_of(c)];
        worst = std::max(worst, std::abs(gap));
        wrong = wrong || std::abs(gap) > 1e-6;
      } else if (!c.infeasible) {
        const auto kkt = testing::kkt_residuals(qp, s);  // no reference: the conditions themselves
        wrong = wrong || kkt.stationarity > 1e-6;
      }
      if (wrong) {
        ++tally.false_solved;
        ADD_FAILURE() << (accurate_mode ? "accurate" : "real time") << " solved wrongly, problem " << index
                      << ": " << c.traits << ", objective " << info.objective << " vs IPOPT " << ref.objective
                      << (ref.success ? "" : " (IPOPT failed)");
      }
    }
  }
  auto print = [&problems](const char* mode, const Tally& t) {
    std::printf("%s: solved %d, false solved %d\n", mode, t.solved, t.false_solved);
    for (const auto& [kind, statuses] : t.statuses) {
      const auto gap = t.worst_gap.find(kind);
      std::printf("  %s (%d): worst objective gap %.3g;", kind.c_str(), problems.at(kind),
                  gap == t.worst_gap.end() ? 0.0 : gap->second);
      for (const auto& [status, n] : statuses) std::printf(" %s %d", status.c_str(), n);
      std::printf("\n");
    }
  };
  std::printf("corpus: %u problems (%d infeasible by construction), IPOPT failed on %d feasible ones\n",
              count, infeasible_problems, reference_failures);
  print("accurate", accurate);
  print("real time", real_time);
  EXPECT_EQ(accurate.false_solved, 0);
  EXPECT_EQ(real_time.false_solved, 0);
  // Honesty must not come from never answering: the accurate mode solves nearly every feasible problem.
  for (const char* kind : {"box only, feasible", "general rows, feasible"}) {
    if (!problems.count(kind)) continue;
    EXPECT_GE(accurate.statuses[kind]["solved"], static_cast<int>(0.97 * problems[kind])) << kind;
  }
}

}  // namespace
}  // namespace semiactive::solver
