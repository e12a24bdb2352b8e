/// `semiactive qp solve FILE.json [--mode realtime|accurate] [--kappa K] [--iterations N] [--repeat R]`:
/// solves an ocp-qp/1 problem with the FMPC solver and prints one JSON object (status, iterations,
/// objective, u, x, residuals and gap, solve_time_us = median over R solves from the same start).
/// Exit status: 0 solved (or approximate in real-time mode), 2 any other status of a solve (the JSON is
/// printed), 1 bad input (unreadable or malformed file, or data the checks before solving reject).
#include <algorithm>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::apps {
namespace {

struct QpSolveOptions {
  std::string file;
  std::string mode = "realtime";
  double kappa = 1e-2;
  int iterations = 0;  // 0: the mode's default (5 Newton steps, or 100 interior-point iterations)
  int repeat = 1;
  double tolerance = 1e-8;
};

void run_qp_solve(const QpSolveOptions& o) {
  using namespace semiactive::solver;
  using namespace semiactive::ocp_qp_io;
  const OcpQp qp = read_ocp_qp(o.file);
  FmpcSettings settings =
      o.mode == "accurate" ? FmpcSettings::accurate(o.tolerance) : FmpcSettings::real_time(o.kappa);
  settings.kappa = o.kappa;
  if (o.iterations > 0) {
    settings.max_newton_steps = o.iterations;
    settings.max_iterations = o.iterations;
  }
  FmpcSolver solver(qp.dims, settings);
  std::vector<double> times;
  FmpcInfo info;
  for (int i = 0; i < std::max(1, o.repeat); ++i) {
    // The repeats solve the same problem: nothing changed, so the set-up (scaling, checks) is not timed
    // again.
    info = solver.solve(qp, i == 0 ? MatrixChanges::all() : MatrixChanges::none());
    times.push_back(info.solve_time_us);
  }
  std::nth_element(times.begin(), times.begin() + static_cast<long>(times.size() / 2), times.end());
  // Real-time mode stops after its Newton steps, its multipliers of the barrier's size: they carry no
  // certificate. When its iterate leaves the constraints unmet, the accurate mode's Farkas test (its
  // multipliers grow into one on an infeasible problem) decides whether the problem has any solution.
  if (settings.mode == SolveMode::real_time && info.status == SolverStatus::approximate &&
      !(info.relative_primal_residual <= std::max(1e-8, o.tolerance))) {
    FmpcSolver farkas(qp.dims, FmpcSettings::accurate(o.tolerance));
    const FmpcInfo check = farkas.solve(qp, MatrixChanges::all());
    if (check.status == SolverStatus::primal_infeasible) {
      info.status = SolverStatus::primal_infeasible;
      info.detail =
          "the real-time iterate leaves the constraints unmet and the accurate mode's Farkas test "
          "proves that no point satisfies them";
    }
  }
  nlohmann::json out = solution_to_json(qp, solver.solution(), info);
  out["mode"] = std::string(to_string(settings.mode));
  out["solve_time_us"] = times[times.size() / 2];
  std::cout << out.dump() << '\n';
  const std::string what = "qp solve: " + std::string(to_string(info.status)) +
                           (info.detail.empty() ? "" : ": " + std::string(info.detail));
  if (!has_solution(info.status)) throw std::runtime_error(what);  // the data checks refused the problem
  const bool usable = info.status == SolverStatus::solved ||
                      (info.status == SolverStatus::approximate && settings.mode == SolveMode::real_time);
  if (!usable) {
    std::cout.flush();
    std::cerr << "semiactive: " << what << '\n';
    throw CLI::RuntimeError(2);  // exit status 2, nothing more printed
  }
}

}  // namespace

void register_qp_command(CLI::App& app) {
  auto* qp = app.add_subcommand("qp", "Linear MPC QPs in the ocp-qp/1 format");
  qp->require_subcommand(1);
  auto options = std::make_shared<QpSolveOptions>();
  auto* solve = qp->add_subcommand(
      "solve",
      "Solve an ocp-qp/1 file with the FMPC solver, print one JSON object (see docs/qp.md).\n"
      "Bounds: boxes on u and x, general rows lg <= C x + D u <= ug (keys C, D, lg, ug; null: unbounded).\n"
      "Exit status: 0 status solved, or approximate in realtime mode; 2 any other status of a solve\n"
      "(iteration_limit, numerical_failure, primal_infeasible; the JSON is printed); 1 bad input\n"
      "(unreadable or malformed file, or invalid_data / non_convex / empty_bound_interval).");
  // No CLI::ExistingFile check: a missing file is bad input (exit 1, named by read_ocp_qp), like a malformed
  // one.
  solve->add_option("file", options->file, "ocp-qp/1 JSON file")->required();
  solve->add_option("--mode", options->mode, "realtime (fixed kappa, K Newton steps) or accurate")
      ->check(CLI::IsMember({"realtime", "accurate"}))
      ->capture_default_str();
  solve->add_option("--kappa", options->kappa, "barrier weight of the real-time mode (scaled units)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  solve
      ->add_option("--iterations", options->iterations,
                   "Newton steps (realtime, default 5) or iteration limit (accurate, default 100)")
      ->check(CLI::PositiveNumber);
  solve
      ->add_option("--tolerance", options->tolerance,
                   "accurate mode: relative tolerance of the KKT conditions")
      ->check(CLI::PositiveNumber);
  solve->add_option("--repeat", options->repeat, "solves to time (median reported), set-up excluded")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  solve->callback([options] { run_qp_solve(*options); });
}

}  // namespace semiactive::apps
