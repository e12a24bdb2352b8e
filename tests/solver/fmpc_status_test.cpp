// The statuses of issue 25: what each mode says of infeasible, huge and accuracy-limited problems.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::solver {
namespace {

using nlohmann::json;
using ocp_qp_io::ocp_qp_from_json;

/// The double integrator of data/qp (N = 5, x = position and speed, |u| <= 1), with `stage` merged into
/// every stage and `terminal` into the terminal stage.
json double_integrator(const json& stage = json::object(), int N = 5) {
  json s = {{"A", {{1, 0.1}, {0, 1}}}, {"B", {{0.005}, {0.1}}}, {"b", {0, 0}}, {"Q", {{1, 0}, {0, 0.1}}},
            {"R", {{0.01}}},           {"lbu", {-1}},           {"ubu", {1}}};
  s.update(stage);
  json doc = {{"format", "ocp-qp/1"}, {"N", N}, {"nx", 2}, {"nu", 1}, {"x0", {1.0, 0.0}}};
  doc["stages"] = json::array();
  for (int k = 0; k < N; ++k) doc["stages"].push_back(s);
  doc["terminal"] = {{"Q", {{1, 0}, {0, 0.1}}}};
  return doc;
}

FmpcInfo solve(const json& doc, SolveMode mode) {
  const OcpQp qp = ocp_qp_from_json(doc, "test");
  FmpcSettings settings =
      mode == SolveMode::accurate ? FmpcSettings::accurate(1e-8) : FmpcSettings::real_time(1e-2);
  FmpcSolver solver(qp.dims, settings);
  return solver.solve(qp, MatrixChanges::all());
}

TEST(FmpcStatus, HugeButFiniteConvexDataIsNotCalledNonConvex) {
  json doc = double_integrator({{"Q", {{1e308, 0}, {0, 1e308}}}});
  doc["terminal"]["Q"] = {{1e308, 0}, {0, 1e308}};
  for (const SolveMode mode : {SolveMode::real_time, SolveMode::accurate}) {
    const FmpcInfo info = solve(doc, mode);
    EXPECT_NE(info.status, SolverStatus::non_convex) << to_string(mode) << ": " << info.detail;
    EXPECT_NE(info.status, SolverStatus::invalid_data) << to_string(mode) << ": " << info.detail;
  }
  // A truly indefinite Q still is.
  const json indefinite = double_integrator({{"Q", {{1, 0}, {0, -1}}}});
  EXPECT_EQ(solve(indefinite, SolveMode::accurate).status, SolverStatus::non_convex);
}

TEST(FmpcStatus, AnOptimumAtZeroIsSolvedAgainstTheProblemsOwnScale) {
  // The optimum is x = u = 0 on a bound with a zero multiplier (degenerate): f* = 0, and an interior point
  // reaches f = 1e-16 with a gap of 5e-16. Judged against |f| itself the relative gap stays near 1 and the
  // solve ended numerical_failure ("accuracy limit") within 1e-8 of the optimum (issue 25).
  json on_input = double_integrator({{"R", {{1}}}, {"lbu", {0}}, {"ubu", {1}}});
  on_input["x0"] = {0.0, 0.0};
  json on_state = double_integrator({{"lbx", {0, nullptr}}, {"ubx", {1, nullptr}}});
  on_state["x0"] = {0.0, 0.0};
  for (const json& doc : {on_input, on_state}) {
    const OcpQp qp = ocp_qp_from_json(doc, "test");
    FmpcSolver solver(qp.dims, FmpcSettings::accurate(1e-8));
    const FmpcInfo info = solver.solve(qp, MatrixChanges::all());
    EXPECT_EQ(info.status, SolverStatus::solved) << info.detail;
    EXPECT_LE(std::abs(info.objective), 1e-8);
    EXPECT_LE(info.relative_duality_gap, 1e-8);
  }
}

TEST(FmpcStatus, SizesBeyondTheLimitsAreRefusedBeforeAllocating) {
  json doc = double_integrator();
  doc["nx"] = 100000000;  // issue 25: std::bad_alloc, naming nothing
  try {
    (void)ocp_qp_from_json(doc, "qp.json");
    ADD_FAILURE() << "nx = 1e8 accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("qp.json: nx: is 100000000, at most 2000"), std::string::npos)
        << e.what();
  }
  doc = double_integrator();
  doc["N"] = 1000000;
  try {
    (void)ocp_qp_from_json(doc, "qp.json");
    ADD_FAILURE() << "N = 1e6 accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("qp.json: N: is 1000000"), std::string::npos) << e.what();
  }
  doc = double_integrator();
  doc["N"] = 10000;
  doc["nx"] = 1000;
  doc["nu"] = 1000;
  try {
    (void)ocp_qp_from_json(doc, "qp.json");
    ADD_FAILURE() << "a 1e11-number problem accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("qp.json: N, nx, nu: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semiactive::solver
