// The export step of `bodytwin run`, the step list and the shared JSON
// summaries; the other steps are in step_*.cpp and report_step.cpp.
#include "apps/pipeline/steps.hpp"

#include <Eigen/Core>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/data.hpp"
#include "model/kinematics.hpp"
#include "model/urdf.hpp"

namespace bodytwin::pipeline {
using nlohmann::json;

namespace {

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json mat(const Eigen::Matrix3d& m) {
  json rows = json::array();
  for (int r = 0; r < 3; ++r) rows.push_back(json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return rows;
}

}  // namespace

json segment_table(const Model& model, const std::map<std::string, std::string>& sources,
                   const std::string& default_source) {
  json rows = json::array();
  for (const auto& seg : model.segments) {
    const auto& I = model.I[seg.body];
    const auto it = sources.find(seg.name);
    rows.push_back({{"name", seg.name},
                    {"link", model.body_name[seg.body]},
                    {"mass_kg", I.m},
                    {"com_m", vec(I.com())},
                    {"inertia_com_kgm2", mat(I.inertia_about_com())},
                    {"source", it == sources.end() ? default_source : it->second}});
  }
  return rows;
}

json model_summary(const Model& model, const json& segments) {
  Data data(model);
  forward_kinematics(model, data, Eigen::VectorXd::Zero(model.nq()));
  json j = {{"name", model.name},
            {"nv", model.nv()},
            {"dof_names", model.dof_name},
            {"total_mass_kg", model.total_mass()},
            {"segments", segments}};
  j["markers"] = json::array();
  for (const auto& mk : model.markers)
    j["markers"].push_back({{"name", mk.name},
                            {"link", model.body_name[mk.body]},
                            {"world_m", vec(point_position(data, mk.body, mk.position))}});
  // A joint centre is the origin of the first body of its group at q = 0.
  j["joint_centres"] = json::array();
  for (const auto& g : model.groups) {
    if (g.dofs.empty()) continue;
    j["joint_centres"].push_back({{"name", g.name}, {"world_m", vec(body_pose(data, g.dofs.front()).p)}});
  }
  return j;
}

Step export_step() {
  Step s;
  s.name = "export";
  s.title = "export the personalised model (URDF + summary)";
  s.after = {"scaling", "mri_inertia", "muscles", "muscle_identification"};
  s.declare = [](const SubjectFile&) { return StepInputs{}; };
  s.run = [](StepContext& ctx) {
    // The latest model: MRI-merged when that step ran, else the scaled one.
    const bool mri = ctx.has_upstream("mri_inertia");
    const Model m = load_urdf(ctx.upstream(mri ? "mri_inertia" : "scaling", "model.urdf"));
    std::map<std::string, std::string> sources;
    // Named documents: a range-for over parse(...)["segments"] would iterate a
    // temporary that is already destroyed.
    const json scaled = json::parse(read_file(ctx.upstream("scaling", "segments.json")));
    for (const auto& row : scaled["segments"]) sources[row["segment"]] = row["mass_kg"]["source"];
    if (mri) {
      const json merged = json::parse(read_file(ctx.upstream("mri_inertia", "merge.json")));
      for (const auto& row : merged["segments"])
        if (row["source"] == "mri") sources[row["segment"]] = "MRI (segmented label volume)";
    }
    ctx.write("model.urdf", to_urdf(m));
    // The muscle set next to the URDF (muscle_set_path_for_urdf's naming).
    // The identified set when that step ran (it holds the population muscles too).
    for (const char* step : {"muscle_identification", "muscles"})
      if (ctx.has_upstream(step)) {
        ctx.write("model.muscles.json", read_file(ctx.upstream(step, "muscles.json")));
        break;
      }
    ctx.write("model.json", model_summary(m, segment_table(m, sources, "De Leva 1996")).dump(2) + "\n");
  };
  return s;
}

std::vector<Step> standard_steps() {
  return {joint_centres_step(), scaling_step(), mri_step(),         motion_step(), muscles_step(),
          identify_step(),      export_step(),  exoskeleton_step(), report_step()};
}

}  // namespace bodytwin::pipeline
