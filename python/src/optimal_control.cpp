// The optimal-control engine's worked examples (ocp/examples.hpp): solved with
// IPOPT, results as the Summary and Diagnosis of results.json plus the
// trajectories as arrays.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "ocp/examples.hpp"
#include "python/src/bindings.hpp"

namespace bodytwin::python {
namespace {

using namespace ocp;

/// Rows of equal length as a (rows × columns) array (0 columns if there are none).
Eigen::MatrixXd rows_matrix(const std::vector<std::vector<double>>& rows) {
  const auto cols = rows.empty() ? 0 : static_cast<Eigen::Index>(rows.front().size());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), cols);
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = rows[r][c];
  return m;
}

py::dict ocp_example(const std::string& name, int intervals, const std::string& hessian, int max_iterations,
                     double tolerance, const py::object& progress) {
  const examples::WorkedExample& ex = examples::worked_example(name);
  SolverOptions so = examples::worked_example_options(ex, hessian, max_iterations, tolerance, "hessian");
  InitialGuess guess;
  const Problem pb = ex.make(intervals > 0 ? intervals : ex.default_intervals, &guess);
  Solution sol;
  {
    so.progress = python_progress(progress);
    py::gil_scoped_release release;  // the IPOPT solve
    sol = solve(pb, so, guess);
    so.progress = nullptr;
  }
  py::dict d = to_python(nlohmann::json::parse(results_json(pb, sol)));
  d["title"] = ex.title;
  d["converged"] = sol.summary.converged();
  d["usable"] = sol.summary.usable();
  d["report"] = sol.diagnosis.report();
  d["time_breakdown"] = sol.summary.time_breakdown();
  d["state_names"] = pb.state_names;
  d["control_names"] = pb.control_names;
  py::list stages = d["stages"];
  for (size_t i = 0; i < sol.stages.size(); ++i) {
    const StageResult& s = sol.stages[i];
    py::dict stage = stages[i];
    stage["time"] = Eigen::Map<const Eigen::VectorXd>(s.time.data(), s.time.size()).eval();
    stage["states"] = rows_matrix(s.states);
    stage["controls"] = rows_matrix(s.controls);
    stage["outputs"] = rows_matrix(s.outputs);
    stage["output_names"] = pb.stages[i].output_names;
  }
  return d;
}

}  // namespace

void bind_optimal_control(py::module_& m) {
  m.def(
      "ocp_examples",
      [] {
        std::map<std::string, std::string> titles;
        for (const auto& [name, ex] : examples::worked_examples()) titles[name] = ex.title;
        return titles;
      },
      "The worked optimal-control examples: name -> title.");
  m.def("ocp_example", &ocp_example, py::arg("name"), py::arg("intervals") = 0, py::arg("hessian") = "auto",
        py::arg("max_iterations") = 3000, py::arg("tolerance") = 0.0, py::arg("progress") = py::none(),
        "Solves a worked optimal-control example (ocp_examples(): cartpole, double-integrator, bryson-denham, "
        "pendulum-spring, squat, squat-effort) by multiple shooting and IPOPT, as `bodytwin ocp example`: "
        "intervals (0: the example's), hessian 'auto'|'lbfgs'|'exact'|'gauss-newton'|'block-sr1', IPOPT "
        "max_iterations and tolerance (0: the example's). Returns the keys of results.json (status, "
        "ipopt_status, message, iterations, objective, constraint_violation, wall_time_s, hessian, time_s, "
        "evaluations, variables, constraints, parameters, diagnosis with active_bounds and violations) plus "
        "title, converged (IPOPT reported success), usable, report (the diagnosis as text), time_breakdown, "
        "state_names, control_names, and per stage time (N+1,) [s], states (N+1, nx), controls (N+1, nu) and "
        "outputs in SI units. An IPOPT failure is reported in status, not raised. The GIL is released during the "
        "solve; progress: None or a callable receiving one line per IPOPT iteration.");
}

}  // namespace bodytwin::python
