// The scaling step: the subject's own 39-DoF model from its static trial and
// landmarks, by the same calib code as `bodytwin scale`
// (calib/scale_inputs.hpp static_marker_means, calib/scaling.hpp
// scale_subject, calib/scaling_export.hpp writers); functional joint centres
// come from the joint_centres step when the subject file lists trials.
//
// Outputs (OUTDIR/scaling/): the files of `bodytwin scale` (model.urdf,
// segments.csv, segments.json, scaling.json, markers.csv, model.svg; formats
// in calib/scaling_export.hpp), with two differences that keep the cache
// exact: the subject's id and the subject file's path are the report's (a
// renamed subject does not redo the scaling and the MRI), so scaling.json
// leaves them out and the model keeps the template's name; and file names are
// written as the subject file spells them (SubjectFile::as_written).
#include "apps/pipeline/steps.hpp"
#include "calib/scale_inputs.hpp"
#include "calib/scaling_export.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/urdf.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

json measurements_json(const calib::Measurements& m) {
  auto side = [](const std::array<std::optional<double>, 2>& w) {
    json j = json::array();
    for (const auto& v : w) j.push_back(v ? json(*v) : json());
    return j;
  };
  return {{"marker_diameter_m", m.marker_diameter},
          {"knee_width_m", side(m.knee_width)},
          {"ankle_width_m", side(m.ankle_width)},
          {"elbow_width_m", side(m.elbow_width)}};
}

/// Functional centres written by the joint_centres step (trial order; a later
/// trial of the same joint wins, as in calib::functional_joint_centres).
std::map<std::string, calib::KnownJointCentre> known_centres(const std::string& file) {
  std::map<std::string, calib::KnownJointCentre> known;
  const json j = json::parse(read_file(file));
  for (const auto& t : j.at("trials")) {
    const auto& c = t.at("centre_lab_m");
    known[t.at("joint").get<std::string>()] = calib::KnownJointCentre{
        Eigen::Vector3d(c[0].get<double>(), c[1].get<double>(), c[2].get<double>()), t.at("source").get<std::string>()};
  }
  return known;
}

}  // namespace

Step scaling_step() {
  Step s;
  s.name = "scaling";
  s.title = "scale the 39-DoF body to the subject (static trial landmarks, De Leva 1996 inertia; as bodytwin scale)";
  s.after = {"joint_centres"};
  s.declare = [](const SubjectFile& subj) {
    const calib::SubjectDescription& d = subj.description;
    StepInputs in;
    in.files.push_back({"static_trial.file", subj.input_path("static_trial.file")});
    json segments = json::object();
    for (const auto& [seg, markers] : d.marker_set.segments) segments[seg] = markers;
    in.settings = {{"mass_kg", d.mass_kg},
                   {"stature_m", d.stature_m},
                   {"sex", to_string(d.sex)},
                   {"measurements", measurements_json(d.measurements)},
                   {"marker_set", {{"landmarks", d.marker_set.landmarks}, {"segments", segments}}},
                   {"static_frames", {d.static_trial.frames.first, d.static_trial.frames.last}}};
    return in;
  };
  s.run = [](StepContext& ctx) {
    const SubjectFile& subj = ctx.subject;
    calib::SubjectDescription d = subj.description;
    const calib::Recording st = calib::read_recording(d.static_trial.file);
    const calib::StaticMarkers means =
        calib::static_marker_means(st, d.static_trial.frames, d.field("static_trial.frames"));
    calib::check_static_extent(d, means);
    const auto known = ctx.has_upstream("joint_centres")
                           ? known_centres(ctx.upstream("joint_centres", "joint_centres.json"))
                           : std::map<std::string, calib::KnownJointCentre>{};
    calib::ScaledSubject sc = calib::scale_subject(d, means, known);
    for (const auto& w : sc.warnings) ctx.warning(subj.as_written(w));
    sc.model.name = "bodytwin_fullbody";
    // Paths as the subject file writes them; identity left to the report.
    d = subj.as_written_description();
    json scaling = json::parse(calib::scaling_json(d, sc));
    scaling["subject"].erase("id");
    scaling["subject"].erase("source");
    ctx.write("model.urdf", to_urdf(sc.model));
    ctx.write("segments.csv", subj.as_written(calib::segments_csv(sc)));
    ctx.write("segments.json", subj.as_written(calib::segments_json(sc)));
    ctx.write("scaling.json", subj.as_written(scaling.dump(2) + "\n"));
    ctx.write("markers.csv", calib::markers_csv(sc));
    ctx.write("model.svg", calib::model_svg(sc));
  };
  return s;
}

}  // namespace bodytwin::pipeline
