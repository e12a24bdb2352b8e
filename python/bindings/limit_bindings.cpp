/// semiactive._core._limit: the clairvoyant limit of a scenario (limit/scenario_limit.hpp), as `semiactive
/// limit` computes it.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "semiactive/limit/limit_files.hpp"
#include "semiactive/limit/scenario_limit.hpp"

namespace py = pybind11;

namespace semiactive::python {

void register_limit(py::module_& m) {
  m.def(
      "_limit",
      [](const sim::Scenario& scenario, double tyre_load_weight, int front, bool match_passive,
         const std::vector<std::string>& starts, int refined_starts, int max_iterations,
         const std::string& comfort_weighting) {
        limit::ScenarioLimitSettings settings;
        settings.scp.comfort_weighting =
            limit::comfort_weighting_from(comfort_weighting, "comfort_weighting");
        settings.start_laws = starts;
        settings.refined_starts = refined_starts;
        settings.scp.max_iterations = max_iterations;
        settings.scp.tyre_load_weight = tyre_load_weight;
        limit::check(settings.scp);
        nlohmann::json limit_json, front_json;
        std::vector<model::CornerVector> commands;
        {
          const py::gil_scoped_release release;
          const limit::ScenarioLimitProblem problem(scenario, settings);
          std::vector<limit::ScenarioLimit> points;
          limit::ScenarioLimit chosen;
          if (match_passive) {
            chosen = problem.at_road_holding(problem.law_metrics().front().tyre_load_rms_ratio, points);
          } else if (front > 0) {
            points = limit::limit_front(problem, limit::front_weights(front));
            chosen = limit::best_comfort_at_passive_road_holding(problem, points);
          } else {
            chosen = problem.solve(tyre_load_weight);
          }
          limit_json = limit::limit_to_json(problem, chosen);
          if (!points.empty()) front_json = limit::front_to_json(problem, points);
          commands = std::move(chosen.commands);
        }
        py::array_t<double> sequence({static_cast<py::ssize_t>(commands.size()), py::ssize_t{4}});
        auto view = sequence.mutable_unchecked<2>();
        for (std::size_t k = 0; k < commands.size(); ++k)
          for (int c = 0; c < 4; ++c) view(static_cast<py::ssize_t>(k), c) = commands[k](c);
        py::dict out;
        out["commands"] = sequence;
        out["limit"] = json_text(limit_json);
        out["front"] = front_json.is_null() ? std::string() : json_text(front_json);
        return out;
      },
      py::arg("scenario"), py::arg("tyre_load_weight"), py::arg("front"), py::arg("match_passive"),
      py::arg("starts"), py::arg("refined_starts"), py::arg("max_iterations"), py::arg("comfort_weighting"));
}

}  // namespace semiactive::python
