#include "calib/scaling_export.hpp"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/format.hpp"
#include "core/svg_plot.hpp"
#include "model/kinematics.hpp"
#include "model/urdf.hpp"

namespace bodytwin::calib {

namespace {

using nlohmann::json;

/// CSV field: quoted when it holds a comma, quote or newline (RFC 4180).
std::string csv(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string g(double v) { return format_significant(v, 10); }

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::string segments_csv(const ScaledSubject& sc) {
  std::ostringstream o;
  o << "segment,length_m,length_measured,length_source,mass_kg,com_x_m,com_y_m,com_z_m,"
       "ixx_kgm2,iyy_kgm2,izz_kgm2,ixy_kgm2,ixz_kgm2,iyz_kgm2,deleva_row,inertia_source\n";
  for (const auto& s : sc.segments) {
    const auto& I = s.inertial.inertia_com;
    o << s.segment << "," << g(s.length) << "," << (s.length_measured ? "yes" : "no") << "," << csv(s.length_source)
      << "," << g(s.inertial.mass) << "," << g(s.inertial.com.x()) << "," << g(s.inertial.com.y()) << ","
      << g(s.inertial.com.z()) << "," << g(I(0, 0)) << "," << g(I(1, 1)) << "," << g(I(2, 2)) << "," << g(I(0, 1))
      << "," << g(I(0, 2)) << "," << g(I(1, 2)) << "," << csv(s.deleva_row) << "," << csv(s.inertia_source) << "\n";
  }
  return o.str();
}

std::string segments_json(const ScaledSubject& sc) {
  json segs = json::array();
  for (const auto& s : sc.segments) {
    json I = json::array();
    for (int r = 0; r < 3; ++r)
      I.push_back(
          json::array({s.inertial.inertia_com(r, 0), s.inertial.inertia_com(r, 1), s.inertial.inertia_com(r, 2)}));
    segs.push_back({{"segment", s.segment},
                    {"length_m", {{"value", s.length}, {"measured", s.length_measured}, {"source", s.length_source}}},
                    {"mass_kg", {{"value", s.inertial.mass}, {"source", s.inertia_source}}},
                    {"com_m", {{"value", vec(s.inertial.com)}, {"source", s.inertia_source}}},
                    {"inertia_com_kgm2", {{"value", I}, {"source", s.inertia_source}}},
                    {"deleva_row", s.deleva_row}});
  }
  json j = {{"units", "m, kg, kg m^2; COM and inertia in the segment frame (model/fullbody_template.hpp)"},
            {"total_mass_kg", sc.model.total_mass()},
            {"segments", segs}};
  return j.dump(2) + "\n";
}

std::string scaling_json(const SubjectDescription& subject, const ScaledSubject& sc) {
  const auto ref = deleva1996_reference(subject.sex);
  json lengths = json::array();
  for (const auto& l : sc.lengths)
    lengths.push_back({{"name", l.name},
                       {"value_m", l.value},
                       {"reference_m", l.reference},
                       {"scale_factor", l.value / l.reference},
                       {"stature_default_m", l.stature_default},
                       {"measured", l.measured},
                       {"source", l.source}});
  json centers = json::array();
  for (const auto& c : sc.joint_centres) {
    json jc = {{"joint", c.joint}, {"lab_m", vec(c.lab)}, {"source", c.source}};
    if (c.has_regression) {
      jc["regression_lab_m"] = vec(c.regression_lab);
      jc["regression_source"] = c.regression_source;
      jc["distance_from_regression_m"] = (c.lab - c.regression_lab).norm();
    }
    centers.push_back(jc);
  }
  json functional = json::array();
  for (const auto& f : subject.functional_trials)
    functional.push_back({{"file", f.file}, {"joint", f.joint}, {"method", f.method}});
  json j = {{"subject",
             {{"id", subject.id},
              {"mass_kg", subject.mass_kg},
              {"stature_m", subject.stature_m},
              {"sex", to_string(subject.sex)},
              {"bmi_kg_m2", subject.mass_kg / (subject.stature_m * subject.stature_m)},
              {"source", subject.source}}},
            {"factors",
             {{"stature",
               {{"value", sc.stature_factor},
                {"source", "subject.stature_m / De Leva 1996 reference stature " + format_number(ref.stature_m) +
                               " m (" + to_string(subject.sex) + ")"}}},
              {"mass",
               {{"value", sc.mass_factor},
                {"source", "subject.mass_kg / De Leva 1996 reference mass " + format_number(ref.mass_kg) +
                               " kg; segment masses are the table's percentages of subject.mass_kg"}}}}},
            {"lengths", lengths},
            {"joint_centres", centers},
            {"default_segments", sc.default_segments},
            {"inputs", {{"static_trial", subject.static_trial.file}, {"functional_trials", functional}}},
            {"model",
             {{"dofs", sc.model.nv()}, {"markers", sc.model.markers.size()}, {"total_mass_kg", sc.model.total_mass()}}},
            {"warnings", sc.warnings}};
  return j.dump(2) + "\n";
}

std::string markers_csv(const ScaledSubject& sc) {
  std::ostringstream o;
  o << "marker,segment,x_m,y_m,z_m,static_lab_x_m,static_lab_y_m,static_lab_z_m\n";
  for (const auto& m : sc.markers)
    o << csv(m.name) << "," << m.segment << "," << g(m.local.x()) << "," << g(m.local.y()) << "," << g(m.local.z())
      << "," << g(m.lab.x()) << "," << g(m.lab.y()) << "," << g(m.lab.z()) << "\n";
  return o.str();
}

FrontView model_front_view(const ScaledSubject& sc) {
  const Model& m = sc.model;
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  // Segment lines: every massive body's origin joined to its parent segment's
  // origin; a segment no other segment hangs from (head, hands, feet) is drawn
  // its own length from its origin through its centre of mass, so the figure
  // reaches the vertex and the soles instead of ending at the neck and ankles.
  FrontView v;
  std::vector<double>&y = v.line_y, &z = v.line_z;
  auto origin = [&](int body) { return body_pose(d, body).p; };
  auto segment_parent = [&](int body) {
    int p = m.parent[body];
    while (p >= 0 && !(m.I[p].m > 0)) p = m.parent[p];
    return p;
  };
  std::set<int> parents;
  for (const auto& s : m.segments) parents.insert(segment_parent(s.body));
  auto line = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    y.insert(y.end(), {a.y(), b.y(), std::nan("")});
    z.insert(z.end(), {a.z(), b.z(), std::nan("")});
  };
  for (const auto& s : m.segments) {
    if (const int p = segment_parent(s.body); p >= 0) line(origin(p), origin(s.body));
    if (parents.count(s.body)) continue;
    const auto X = body_pose(d, s.body);
    const Eigen::Vector3d towards_com = X.R * m.I[s.body].com();
    for (const auto& r : sc.segments)
      if (r.segment == s.name && towards_com.norm() > 0) line(X.p, X.p + r.length * towards_com.normalized());
  }
  for (const auto& mk : m.markers) {
    const Eigen::Vector3d p = point_position(d, mk.body, mk.position);
    v.marker_y.push_back(p.y());
    v.marker_z.push_back(p.z());
  }
  return v;
}

std::string model_svg(const ScaledSubject& sc) {
  const FrontView v = model_front_view(sc);
  const double half = 0.35 * sc.dims.stature;  // arms and hands fit at q = 0
  SvgPlot plot("Front view at q = 0, " + std::to_string(sc.default_segments.size()) + " default lengths",
               "y (left) [m]", "z (up) [m]");
  plot.add_line(v.line_y, v.line_z, "segments (joint centre to joint centre)");
  plot.add_points(v.marker_y, v.marker_z, "markers");
  plot.x_range(-half, half).y_range(0, sc.dims.stature * 1.05).size(520, 720);
  return plot.to_svg();
}

std::vector<std::string> scaling_output_files(const std::string& outdir) {
  std::vector<std::string> files;
  for (const char* name : {"model.urdf", "segments.csv", "segments.json", "scaling.json", "markers.csv", "model.svg"})
    files.push_back((std::filesystem::path(outdir) / name).string());
  return files;
}

void check_scaling_outputs(const SubjectDescription& subject, const std::string& outdir) {
  check_output_folder(outdir);
  check_outputs(scaling_output_files(outdir), subject.input_files());
}

void write_scaling_outputs(const SubjectDescription& subject, const ScaledSubject& scaled, const std::string& outdir) {
  check_scaling_outputs(subject, outdir);
  ensure_directory(outdir);
  const auto inputs = subject.input_files();
  const std::vector<std::string> files = scaling_output_files(outdir);
  save_urdf(scaled.model, files[0], inputs);
  write_file_atomic(files[1], segments_csv(scaled), inputs);
  write_file_atomic(files[2], segments_json(scaled), inputs);
  write_file_atomic(files[3], scaling_json(subject, scaled), inputs);
  write_file_atomic(files[4], markers_csv(scaled), inputs);
  write_file_atomic(files[5], model_svg(scaled), inputs);
}

}  // namespace bodytwin::calib
