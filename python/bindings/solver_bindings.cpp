/// The FMPC solver on an ocp-qp/1 problem (a file, or the same document built in Python).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace py = pybind11;

namespace semiactive::python {

namespace {

/// Solves with the settings of `semiactive qp solve` (same defaults); returns solution_to_json's text.
std::string solve(const solver::OcpQp& qp, const std::string& mode, double kappa, int iterations,
                  double tolerance) {
  using namespace semiactive::solver;
  using namespace semiactive::ocp_qp_io;
  if (mode != "realtime" && mode != "accurate")
    throw std::invalid_argument("solve_qp: mode: must be \"realtime\" or \"accurate\", got \"" + mode + "\"");
  FmpcSettings settings =
      mode == "accurate" ? FmpcSettings::accurate(tolerance) : FmpcSettings::real_time(kappa);
  settings.kappa = kappa;
  if (iterations > 0) {
    settings.max_newton_steps = iterations;
    settings.max_iterations = iterations;
  }
  FmpcInfo info;
  std::string text;
  {
    const py::gil_scoped_release release;
    FmpcSolver fmpc(qp.dims, settings);
    info = fmpc.solve(qp);
    nlohmann::json out = solution_to_json(qp, fmpc.solution(), info);
    out["mode"] = std::string(to_string(settings.mode));
    out["solve_time_us"] = info.solve_time_us;
    out["detail"] = std::string(info.detail);
    text = json_text(out);
  }
  return text;
}

}  // namespace

void register_solver(py::module_& m) {
  m.def(
      "_solve_qp_file",
      [](const std::filesystem::path& file, const std::string& mode, double kappa, int iterations,
         double tolerance) {
        return solve(ocp_qp_io::read_ocp_qp(file), mode, kappa, iterations, tolerance);
      },
      py::arg("file"), py::arg("mode"), py::arg("kappa"), py::arg("iterations"), py::arg("tolerance"));
  m.def(
      "_solve_qp_json",
      [](const std::string& document, const std::string& mode, double kappa, int iterations,
         double tolerance) {
        const nlohmann::json j = nlohmann::json::parse(document);
        return solve(ocp_qp_io::ocp_qp_from_json(j, "problem"), mode, kappa, iterations, tolerance);
      },
      py::arg("document"), py::arg("mode"), py::arg("kappa"), py::arg("iterations"), py::arg("tolerance"));
}

}  // namespace semiactive::python
