// The functional joint-centre step: every functional trial of the subject
// file fitted with the same code as `bodytwin scale` (calib/scale_inputs.hpp
// fit_functional_trials, i.e. calib/functional_joint.hpp as in `bodytwin
// joint-centre`), with segment frames from the static trial so the centres
// are in the static trial's lab frame, where the scaling step uses them.
//
// Outputs (OUTDIR/joint_centres/):
//   joint_centres.json  {"units", "static_trial", "trials": [{"joint", "file",
//       "method", "centre_lab_m" (static-trial lab frame [m]), "source" (how it
//       was found, as the scaler reports it), "rms_residual_m", "ci95_radius_m",
//       "frames", "frames_used", "range_of_motion_rad" (about the parent x, y,
//       z axes), "conditioning", "has_axis", "axis_lab" (hinges), "residual_m"
//       (per frame of the trial; null where a frame was not used), "warnings"}]}
//   residuals_<i>_<joint>.svg  per-frame model residual [mm] of trial i.
// File names in the outputs are those the subject file uses (see
// SubjectFile::as_written), so a copied subject folder gives identical files.
#include <cmath>
#include <cstdio>

#include "apps/pipeline/steps.hpp"
#include "calib/scale_inputs.hpp"
#include "core/svg_plot.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json trial_json(const SubjectFile& subj, const calib::FunctionalTrialFit& f) {
  const calib::FunctionalJointSummary& r = f.result;
  json residual = json::array();
  for (Eigen::Index i = 0; i < r.residual.size(); ++i)
    residual.push_back(std::isfinite(r.residual[i]) ? json(r.residual[i]) : json());
  json t = {{"joint", f.joint},
            {"file", subj.as_written(f.file)},
            {"method", calib::to_string(r.method)},
            {"centre_lab_m", vec(f.center.lab)},
            {"centre_parent_m", vec(r.centre_parent)},
            {"source", subj.as_written(f.center.source)},
            {"rms_residual_m", r.rms_residual},
            {"ci95_radius_m", r.ci95.radius},
            {"frames", r.frames},
            {"frames_used", r.frames_used},
            {"range_of_motion_rad", vec(r.range_of_motion)},
            {"conditioning", r.conditioning},
            {"has_axis", r.has_axis},
            {"residual_m", residual},
            {"warnings", r.warnings}};
  if (r.has_axis) t["axis_lab"] = vec(r.axis_lab);
  return t;
}

std::string residual_svg(const SubjectFile& subj, const calib::FunctionalTrialFit& f) {
  const calib::FunctionalJointSummary& r = f.result;
  std::vector<double> frame, mm;
  for (Eigen::Index i = 0; i < r.residual.size(); ++i) {
    frame.push_back(static_cast<double>(i));
    mm.push_back(r.residual[i] * 1e3);  // NaN (unused frame) breaks the line
  }
  char rms[32];
  std::snprintf(rms, sizeof rms, "%.2f", r.rms_residual * 1e3);
  SvgPlot plot(f.joint + ": " + calib::to_string(r.method) + " residual per frame (" + subj.as_written(f.file) + ")",
               "frame of the trial (0-based)", "model residual [mm]");
  plot.add_line(frame, mm, "residual");
  if (!frame.empty())
    plot.add_line({frame.front(), frame.back()}, {r.rms_residual * 1e3, r.rms_residual * 1e3},
                  std::string("RMS ") + rms + " mm", "#d62728", true);
  return plot.to_svg();
}

}  // namespace

std::string residual_plot_name(std::size_t trial, const std::string& joint) {
  return "residuals_" + std::to_string(trial) + "_" + joint + ".svg";
}

Step joint_centres_step() {
  Step s;
  s.name = "joint_centres";
  s.title = "functional joint centres from the movement trials (calib/functional_joint, as bodytwin scale)";
  s.mem_mb = 1000;
  s.wanted = [](const SubjectFile& subj) { return !subj.description.functional_trials.empty(); };
  s.wanted_key = "functional_trials";
  s.declare = [](const SubjectFile& subj) {
    StepInputs in;
    in.files.push_back({"static_trial.file", subj.input_path("static_trial.file")});
    json trials = json::array();
    const auto& ft = subj.description.functional_trials;
    for (std::size_t i = 0; i < ft.size(); ++i) {
      const std::string key = "functional_trials[" + std::to_string(i) + "].file";
      in.files.push_back({key, subj.existing_input(ft[i].file, key)});
      trials.push_back({{"joint", ft[i].joint},
                        {"method", ft[i].method},
                        {"parent_markers", ft[i].parent_markers},
                        {"child_markers", ft[i].child_markers},
                        {"frames", {ft[i].frames.first, ft[i].frames.last}}});
    }
    const auto& st = subj.description.static_trial;
    // The hinge's landmark hint uses the marker set's epicondyle markers.
    in.settings = {{"static_frames", {st.frames.first, st.frames.last}},
                   {"trials", trials},
                   {"landmarks", subj.description.marker_set.landmarks}};
    return in;
  };
  s.run = [](StepContext& ctx) {
    const calib::SubjectDescription& d = ctx.subject.description;
    const auto say = [&ctx](const std::string& line) { ctx.progress(ctx.subject.as_written(line)); };
    const calib::Recording st = calib::read_recording(d.static_trial.file);
    const calib::StaticMarkers means =
        calib::static_marker_means(st, d.static_trial.frames, d.field("static_trial.frames"));
    calib::check_static_extent(d, means);
    const std::vector<calib::FunctionalTrialFit> fits = calib::fit_functional_trials(d, st, means, say);
    json trials = json::array();
    for (std::size_t i = 0; i < fits.size(); ++i) {
      trials.push_back(trial_json(ctx.subject, fits[i]));
      ctx.write(residual_plot_name(i, fits[i].joint), residual_svg(ctx.subject, fits[i]));
    }
    const json j = {{"units",
                     "m, rad; centre_lab_m in the static trial's lab frame, centre_parent_m in the parent frame "
                     "(origin at the parent markers' centroid, lab axes, in the static trial); residuals per frame "
                     "of each trial"},
                    {"static_trial", ctx.subject.as_written(d.static_trial.file)},
                    {"trials", trials}};
    ctx.write("joint_centres.json", j.dump(2) + "\n");
  };
  return s;
}

}  // namespace bodytwin::pipeline
