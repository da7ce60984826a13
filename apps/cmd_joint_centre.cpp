// `bodytwin joint-centre`: functional joint centre or hinge axis from a
// movement trial (calib/functional_joint.hpp).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/command_registry.hpp"
#include "calib/functional_joint.hpp"
#include "calib/recording.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/svg_plot.hpp"

namespace bodytwin::app {
namespace {

constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / 3.14159265358979323846;

struct JointCentreOptions {
  std::string trial, static_trial, parent, child, method = "score", outdir;
  bool json = false, no_refine = false;
  int bootstrap = 200;
  unsigned long long seed = 20021;
};

std::vector<std::string> split_names(const std::string& text, const std::string& what) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) {
    const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b == std::string::npos) throw InputError(what + ": empty marker name in '" + text + "'");
    out.push_back(item.substr(b, e - b + 1));
  }
  if (out.size() < 3)
    throw InputError(what + ": a segment needs at least 3 markers, got " + std::to_string(out.size()) + " ('" + text +
                     "')");
  return out;
}

// Marker trajectories (N × 3, metres) of `names`; a name the file lacks is an
// error that lists what the file has.
std::vector<calib::MarkerTrajectory> trajectories(const calib::Recording& rec, const std::vector<std::string>& names,
                                                  const std::string& what) {
  std::vector<calib::MarkerTrajectory> out;
  for (const auto& n : names) {
    const int k = rec.find_marker(n);
    if (k < 0) {
      std::string have;
      for (size_t j = 0; j < rec.markers.size() && j < 12; ++j) have += (j ? ", " : "") + rec.markers[j].name;
      if (rec.markers.size() > 12) have += ", ...";
      throw InputError(what + ": marker '" + n + "' is not in " + rec.source + " (it has " +
                       std::to_string(rec.markers.size()) + " markers: " + have + "); check --parent/--child");
    }
    out.emplace_back(rec.markers[k].position.transpose().cast<double>());
  }
  return out;
}

std::vector<double> mm(const Eigen::Vector3d& v) { return {v.x() * kMm, v.y() * kMm, v.z() * kMm}; }

nlohmann::json to_json(const calib::FunctionalJointSummary& r, const calib::SegmentPoses& p,
                       const calib::SegmentPoses& c, const JointCentreOptions& o) {
  nlohmann::json j;
  j["method"] = calib::to_string(r.method);
  j["trial"] = o.trial;
  j["reference"] = o.static_trial.empty() ? "first frame of the trial with all markers visible" : o.static_trial;
  j["frames"] = {{"total", r.frames},
                 {"used", r.frames_used},
                 {"parent_skipped", r.parent_skipped},
                 {"child_skipped", r.child_skipped}};
  j["segment_frames"] = {
      {"definition",
       "origin at the reference centroid of the segment's markers, axes parallel to the lab axes at the reference"},
      {"parent_origin_lab_mm", mm(p.geometry.origin_lab)},
      {"child_origin_lab_mm", mm(c.geometry.origin_lab)},
      {"parent_markers", p.geometry.marker_names},
      {"child_markers", c.geometry.marker_names}};
  j["centre_parent_mm"] = mm(r.centre_parent);
  j["centre_child_mm"] = mm(r.centre_child);
  j["centre_lab_mm"] = mm(r.centre_lab);
  if (r.has_axis) {
    j["axis_parent"] = {r.axis_parent.x(), r.axis_parent.y(), r.axis_parent.z()};
    j["axis_child"] = {r.axis_child.x(), r.axis_child.y(), r.axis_child.z()};
    j["axis_lab"] = {r.axis_lab.x(), r.axis_lab.y(), r.axis_lab.z()};
    j["axis_point_lab_mm"] = mm(r.centre_lab);
    j["ci95_axis_deg"] = r.ci95.axis_angle * kDeg;
  }
  j["rms_residual_mm"] = r.rms_residual * kMm;
  j["pose_fit_rms_mm"] = {{"parent", r.parent_fit_rms * kMm}, {"child", r.child_fit_rms * kMm}};
  j["range_of_motion_deg"] = {
      {"x", r.range_of_motion.x() * kDeg}, {"y", r.range_of_motion.y() * kDeg}, {"z", r.range_of_motion.z() * kDeg}};
  j["conditioning"] = r.conditioning;
  j["singular_values"] = std::vector<double>(r.singular_values.data(), r.singular_values.data() + 6);
  j["ci95_mm"] = {{"radius", r.ci95.radius * kMm},
                  {"semi_axes", mm(r.ci95.semi_axes)},
                  {"samples", r.ci95.samples},
                  {"frame", "parent"}};
  if (r.refined)
    j["refinement"] = {
        {"status", r.refinement.status == calib::RefineSummary::Status::Converged       ? "converged"
                   : r.refinement.status == calib::RefineSummary::Status::NoConvergence ? "no_convergence"
                                                                                        : "failed"},
        {"message", r.refinement.message},
        {"iterations", r.refinement.iterations},
        {"huber_scale_mm", r.refinement.huber_scale * kMm},
        {"downweighted_frames", r.refinement.downweighted_frames}};
  j["warnings"] = r.warnings;
  return j;
}

std::string svg_residuals(const calib::FunctionalJointSummary& r, const calib::SegmentPoses& p,
                          const calib::SegmentPoses& c, const calib::Recording& rec) {
  std::vector<double> t(r.frames), joint(r.frames), pf(r.frames), cf(r.frames);
  for (int i = 0; i < r.frames; ++i) {
    t[i] = i < rec.time.size() ? rec.time(i) : i;
    joint[i] = r.residual(i) * kMm;
    pf[i] = p.residual(i) * kMm;
    cf[i] = c.residual(i) * kMm;
  }
  SvgPlot plot(
      "Joint centre residuals (" + calib::to_string(r.method) + ", RMS " +
          [&] {
            std::ostringstream s;
            s << std::fixed << std::setprecision(2) << r.rms_residual * kMm;
            return s.str();
          }() +
          " mm)",
      rec.time.size() ? "time [s]" : "frame", "residual [mm]");
  plot.add_line(t, joint, "joint model residual");
  plot.add_line(t, pf, "parent pose fit RMS", "", true);
  plot.add_line(t, cf, "child pose fit RMS", "", true);
  return plot.to_svg();
}

void print_text(const calib::FunctionalJointSummary& r, std::ostream& out) {
  const auto v = [](const Eigen::Vector3d& x, double k) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << "(" << x.x() * k << ", " << x.y() * k << ", " << x.z() * k << ")";
    return s.str();
  };
  out << "joint " << (r.has_axis ? "axis" : "centre") << " by " << calib::to_string(r.method) << ": " << r.frames_used
      << " of " << r.frames << " frames used (" << r.parent_skipped << " parent, " << r.child_skipped
      << " child frames skipped)\n";
  if (r.has_axis) {
    out << "  axis parent frame   " << v(r.axis_parent, 1.0) << "\n"
        << "  axis child frame    " << v(r.axis_child, 1.0) << "\n"
        << "  axis point lab      " << v(r.centre_lab, kMm) << " mm\n";
  }
  out << "  " << (r.has_axis ? "axis point" : "centre    ") << " parent   " << v(r.centre_parent, kMm) << " mm\n"
      << "  " << (r.has_axis ? "axis point" : "centre    ") << " child    " << v(r.centre_child, kMm) << " mm\n"
      << "  " << (r.has_axis ? "axis point" : "centre    ") << " lab      " << v(r.centre_lab, kMm) << " mm (mean)\n"
      << std::fixed << std::setprecision(2) << "  RMS residual        " << r.rms_residual * kMm << " mm (pose fits "
      << r.parent_fit_rms * kMm << " / " << r.child_fit_rms * kMm << " mm)\n"
      << std::setprecision(1) << "  range of motion     " << r.range_of_motion.x() * kDeg << " / "
      << r.range_of_motion.y() * kDeg << " / " << r.range_of_motion.z() * kDeg << " deg about parent x / y / z\n"
      << std::setprecision(3) << "  conditioning        " << r.conditioning << "\n"
      << std::setprecision(2) << "  95% region          radius " << r.ci95.radius * kMm << " mm (" << r.ci95.samples
      << " bootstrap samples)";
  if (r.has_axis) out << ", axis " << r.ci95.axis_angle * kDeg << " deg";
  out << "\n";
  if (r.refined) out << "  refinement          " << r.refinement.brief() << "\n";
}

void run(const JointCentreOptions& o) {
  calib::FunctionalJointOptions fo;
  fo.method = calib::parse_joint_method(o.method, "--method");
  fo.refine = !o.no_refine;
  fo.bootstrap_samples = o.bootstrap;
  fo.seed = o.seed;
  if (const std::string why = fo.validate(); !why.empty()) throw InputError("--bootstrap: " + why);
  const auto parent_names = split_names(o.parent, "--parent");
  const auto child_names = split_names(o.child, "--child");

  std::cerr << "bodytwin: reading " << o.trial << "\n";
  const calib::Recording trial = calib::read_recording(o.trial);
  for (const auto& w : trial.warnings) std::cerr << "bodytwin: warning: " << o.trial << ": " << w << "\n";
  const auto parent_m = trajectories(trial, parent_names, "--trial " + o.trial);
  const auto child_m = trajectories(trial, child_names, "--trial " + o.trial);
  calib::SegmentGeometry pg, cg;
  if (!o.static_trial.empty()) {
    const calib::Recording st = calib::read_recording(o.static_trial);
    pg = calib::geometry_from_static(trajectories(st, parent_names, "--static " + o.static_trial), parent_names,
                                     "--static " + o.static_trial);
    cg = calib::geometry_from_static(trajectories(st, child_names, "--static " + o.static_trial), child_names,
                                     "--static " + o.static_trial);
  } else {
    pg = calib::geometry_from_first_frame(parent_m, parent_names, "--trial " + o.trial + " (parent)");
    cg = calib::geometry_from_first_frame(child_m, child_names, "--trial " + o.trial + " (child)");
  }
  const calib::SegmentPoses p = calib::fit_segment_poses(parent_m, pg);
  const calib::SegmentPoses c = calib::fit_segment_poses(child_m, cg);
  std::cerr << "bodytwin: poses fitted (" << p.valid_frames() << " parent, " << c.valid_frames() << " child of "
            << p.frames() << " frames); estimating with " << o.method << (fo.refine ? " + robust refinement" : "")
            << " and " << fo.bootstrap_samples << " bootstrap samples\n";
  const calib::FunctionalJointSummary r = calib::estimate_functional_joint(p, c, child_m, fo);
  for (const auto& w : r.warnings) std::cerr << "bodytwin: warning: " << w << "\n";

  const nlohmann::json j = to_json(r, p, c, o);
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    print_text(r, std::cout);
  if (!o.outdir.empty()) {
    std::vector<std::string> inputs{o.trial};
    if (!o.static_trial.empty()) inputs.push_back(o.static_trial);
    write_file_atomic(o.outdir + "/joint_centre.json", j.dump(2) + "\n", inputs);
    write_file_atomic(o.outdir + "/joint_centre_residuals.svg", svg_residuals(r, p, c, trial), inputs);
    std::cerr << "bodytwin: wrote " << o.outdir << "/joint_centre.json and " << o.outdir
              << "/joint_centre_residuals.svg\n";
  }
}

void setup(CLI::App& app) {
  auto o = std::make_shared<JointCentreOptions>();
  CLI::App* cmd = app.add_subcommand(
      "joint-centre", "Functional joint centre (SCoRE, sphere fit) or hinge axis (SARA) from a movement trial");
  cmd->alias("joint-center");  // the earlier spelling keeps working in scripts
  cmd->add_option("--trial", o->trial, "movement trial (.c3d, .trc or .csv markers)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--parent", o->parent, "comma-separated markers of the proximal segment (>= 3)")->required();
  cmd->add_option("--child", o->child, "comma-separated markers of the distal segment (>= 3)")->required();
  cmd->add_option("--static", o->static_trial,
                  "static trial defining the segment frames (default: first frame of --trial with all markers)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--method", o->method, "score | sphere (centre) or sara (hinge axis)")->capture_default_str();
  cmd->add_flag("--json", o->json, "print the result as JSON (lengths in mm, angles in deg)");
  cmd->add_option("-o,--output", o->outdir, "directory for joint_centre.json and joint_centre_residuals.svg");
  cmd->add_flag("--no-refine", o->no_refine, "skip the robust (Huber) Ceres refinement");
  cmd->add_option("--bootstrap", o->bootstrap, "bootstrap samples of the 95% region (0 = none)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "bootstrap seed")->capture_default_str();
  cmd->footer(
      "Output: centre in the parent and child segment frames (origin at the reference marker centroid, axes = lab\n"
      "axes at the reference: --static trial or the first fully visible frame) and mean lab position, in mm.\n"
      "Example:\n"
      "  bodytwin joint-centre --trial data/functional/FunctionalLHip.c3d --parent LASI,RASI,LPSI,RPSI \\\n"
      "      --child LF01,LF02,LF03,LF04,LF05 --method score -o out/hip\n"
      "  bodytwin joint-centre --trial data/functional/FunctionalLHip.c3d --parent LASI,RASI,LPSI,RPSI \\\n"
      "      --child LF01,LF02,LF03,LF04,LF05 --method sphere --json");
  cmd->callback([o] { run(*o); });
}

const bool registered = register_command("joint-centre", &setup);

}  // namespace
}  // namespace bodytwin::app
