// The predictive studies of `bodytwin optimize-exo` (predict/lifting_study.hpp,
// predict/walking_study.hpp): the task solved without and with a device of
// the catalogue whose design values are optimised, files written as the CLI
// writes them, the design.json content returned.
#include <pybind11/stl.h>
#include <array>

#include <algorithm>
#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "devices/catalogue.hpp"
#include "model/muscle_set.hpp"
#include "predict/lifting_study.hpp"
#include "predict/walking_study.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_model.hpp"

namespace bodytwin::python {
namespace {

/// The catalogue device `name`, refused unless it spans only joints of `dofs` (the task's model).
devices::DeviceDescription task_device(const std::string& name, const std::vector<std::string>& dofs,
                                       const std::string& task) {
  const std::vector<std::string> fitting = devices::devices_fitting(dofs);
  if (std::find(fitting.begin(), fitting.end(), name) == fitting.end()) {
    std::string list;
    for (const auto& f : fitting) list += (list.empty() ? "" : ", ") + f;
    throw InputError("device: '" + name + "' does not fit the " + task + " task's joints; use " + list);
  }
  return devices::describe(name);
}

ocp::SolverOptions solver_options(double tolerance, int max_iterations, double max_wall_time) {
  if (!(tolerance >= 1e-12 && tolerance <= 1e-2)) throw InputError("tolerance: give a value in [1e-12, 1e-2]");
  if (max_iterations < 1) throw InputError("max_iterations: give at least 1");
  if (!(max_wall_time > 0)) throw InputError("max_wall_time: give seconds > 0");
  ocp::SolverOptions so;
  so.tolerance = so.constraint_tolerance = tolerance;
  so.max_iterations = max_iterations;
  so.max_wall_time = max_wall_time;
  return so;
}

/// `dir` checked and made; the study functions write into it.
std::string output_dir(const std::string& dir) {
  check_output_folder(dir);
  ensure_directory(dir);
  return dir;
}

/// Runs a study (`run(dir, log)` -> a summary with design, converged, failure)
/// into out_dir with the GIL released, and its result as a dict.
template <typename Run>
py::dict run_study(const std::string& out_dir, const py::object& progress, const Run& run) {
  const std::string dir = output_dir(out_dir);
  const auto log = python_progress(progress);
  decltype(run(dir, log)) r;
  {
    py::gil_scoped_release release;  // two IPOPT solves
    r = run(dir, log);
  }
  py::dict d;
  d["design"] = to_python(r.design);
  d["converged"] = r.converged;
  d["failure"] = r.failure;
  return d;
}

py::dict lifting_study(const PyModel& model, const MuscleSet& muscles, const std::string& out_dir,
                       const std::string& device, double box_mass, const std::vector<double>& intervals,
                       const std::string& attachment, const std::string& model_detail, double tolerance,
                       int max_iterations, double max_wall_time, const py::object& progress) {
  predict::LiftingStudyOptions o;
  if (!predict::parse_lifting_detail(model_detail, o.detail))
    throw InputError("model_detail: '" + model_detail + "' is not a lifter; use 'whole-body' or 'spine'");
  const bool spine = o.detail == predict::LiftingDetail::Spine;
  o.device = task_device(device.empty() ? (spine ? "back-spring" : "hip-motor") : device,
                         spine ? predict::lifting_dofs() : predict::whole_body_lifting_dofs(), "lifting");
  if (!devices::parse_attachment(attachment, o.device.attachment))
    throw InputError("attachment: '" + attachment + "' is not rigid or compliant");
  if (!spine && o.device.attachment == devices::Attachment::Compliant)
    throw InputError("attachment: compliant is modelled by the spine lifter only; use model_detail='spine'");
  std::array<int, 3> grid{};
  if (const std::string bad = predict::lifting_intervals(intervals, grid); !bad.empty())
    throw InputError("intervals: " + bad);
  o.set_box_and_grid(box_mass, grid);
  if (const std::string bad = o.lifting.validate({{"box_mass", "box_mass"}}); !bad.empty()) throw InputError(bad);
  o.solver = solver_options(tolerance, max_iterations, max_wall_time);
  return run_study(out_dir, progress, [&](const std::string& dir, const Progress& log) {
    return predict::run_lifting_study(model.model, muscles, o, dir, log);
  });
}

py::dict walking_study(const PyModel& model, const MuscleSet& muscles, const std::string& out_dir,
                       const std::string& device, double speed, const std::vector<double>& intervals, double tolerance,
                       int max_iterations, double max_wall_time, const py::object& progress) {
  predict::WalkingStudyOptions o;
  o.device = task_device(device, predict::walking_dofs(), "walking");
  if (const std::string bad = predict::walking_intervals(intervals, o.walking.intervals); !bad.empty())
    throw InputError("intervals: " + bad + ", e.g. (20, 6)");
  if (!(speed >= 0.3 && speed <= 2.5)) throw InputError("speed: give the walking speed in m/s, 0.3 to 2.5");
  o.walking.speed = speed;
  o.solver = solver_options(tolerance, max_iterations, max_wall_time);
  return run_study(out_dir, progress, [&](const std::string& dir, const Progress& log) {
    return predict::run_walking_study(model.model, muscles, o, dir, log);
  });
}

constexpr const char* kReturns =
    " Returns a dict: design (the content of design.json: the design values with bounds, status, converged, "
    "the report of each solve with IPOPT status, iterations, objective [s] and the task's peaks), converged "
    "(IPOPT reported success for both solves) and failure (the first failed solve's summary, else ''). A "
    "failed solve is reported there, not raised; a failed no-exo solve stops the study. The GIL is released "
    "during the solves; progress: None or a callable receiving one line per solve and IPOPT's reports.";

}  // namespace

void bind_studies(py::module_& m) {
  m.def("lifting_study", &lifting_study, py::arg("model"), py::arg("muscles"), py::arg("out_dir"),
        py::arg("device") = "", py::arg("box_mass") = 15.0, py::arg("intervals") = std::vector<double>{15, 12, 15},
        py::arg("attachment") = "rigid", py::arg("model_detail") = "spine", py::arg("tolerance") = 1e-6,
        py::arg("max_iterations") = 3000, py::arg("max_wall_time") = 600.0, py::arg("progress") = py::none(),
        (std::string(
             "The stoop-lifting study of `bodytwin optimize-exo --task lifting`: a lift of a box of "
             "box_mass [kg] (0-100) predicted on the model (a 39-DoF template URDF, e.g. the scaling's) "
             "and its muscle set, without and with a catalogue device whose design is optimised "
             "(device: '' = back-spring for model_detail 'spine', the 2-DoF spine lifter; hip-motor for "
             "'whole-body', the study's 12-DoF body with the feet on the ground, which hip-spring and "
             "back-spring also fit); intervals: shooting intervals of bend, pause, lift; "
             "attachment 'rigid' or 'compliant' (spine only); IPOPT tolerance, max_iterations and max_wall_time [s] "
             "per solve. Writes the CLI's files into out_dir (trajectories, solver, design.json, "
             "SVG plots).") +
         kReturns)
            .c_str());
  m.def("walking_study", &walking_study, py::arg("model"), py::arg("muscles"), py::arg("out_dir"),
        py::arg("device") = "ankle-spring", py::arg("speed") = 1.2, py::arg("intervals") = std::vector<double>{20, 6},
        py::arg("tolerance") = 1e-6, py::arg("max_iterations") = 3000, py::arg("max_wall_time") = 600.0,
        py::arg("progress") = py::none(),
        (std::string("The walking study of `bodytwin optimize-exo --task walking`: one periodic step at speed "
                     "[m/s] (0.3-2.5), mirrored into the stride, predicted on the model and its muscle set "
                     "without and with the catalogue device (ankle-spring or hip-spring) whose stiffness and "
                     "rest angle are optimised; intervals: shooting intervals of single and double support; "
                     "IPOPT tolerance, max_iterations and max_wall_time [s] per solve. Writes the CLI's files "
                     "into out_dir (trajectories, solver, design.json, Figure 2 and ankle-moment SVGs).") +
         kReturns)
            .c_str());
}

}  // namespace bodytwin::python
