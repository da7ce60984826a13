#include "calib/opensim_names.hpp"

#include "core/error.hpp"

namespace bodytwin::calib {

namespace {

std::vector<OpenSimCoordinate> coordinates(OpenSimGaitModel model) {
  std::vector<OpenSimCoordinate> c = {{"root_tx", "pelvis_tx", 1},
                                      {"root_tz", "pelvis_ty", 1},
                                      {"root_ty", "pelvis_tz", -1},
                                      {"root_tilt", "pelvis_tilt", -1},
                                      {"root_list", "pelvis_list", 1},
                                      {"root_rotation", "pelvis_rotation", 1},
                                      {"lumbar_flexion", "lumbar_extension", -1},
                                      {"lumbar_bending", "lumbar_bending", 1},
                                      {"lumbar_rotation", "lumbar_rotation", 1}};
  const int knee = model == OpenSimGaitModel::Gait2392 ? -1 : 1;
  for (const std::string s : {"_r", "_l"}) {
    c.push_back({"hip_flexion" + s, "hip_flexion" + s, 1});
    c.push_back({"hip_adduction" + s, "hip_adduction" + s, 1});
    c.push_back({"hip_rotation" + s, "hip_rotation" + s, 1});
    c.push_back({"knee_flexion" + s, "knee_angle" + s, knee});
    c.push_back({"ankle_flexion" + s, "ankle_angle" + s, 1});
    c.push_back({"ankle_inversion" + s, "subtalar_angle" + s, 1});
    if (model != OpenSimGaitModel::Rajagopal2015) continue;
    c.push_back({"shoulder_flexion" + s, "arm_flex" + s, 1});
    c.push_back({"shoulder_adduction" + s, "arm_add" + s, 1});
    c.push_back({"shoulder_rotation" + s, "arm_rot" + s, 1});
    c.push_back({"elbow_flexion" + s, "elbow_flex" + s, 1});
  }
  return c;
}

/// Renames the columns `from` (with or without a _moment/_force suffix) to
/// `to`, negating where the sign is −1.
OpenSimTable rename(OpenSimTable t, OpenSimGaitModel model, bool to_opensim) {
  for (const auto& c : opensim_coordinates(model)) {
    const std::string& from = to_opensim ? c.dof : c.coordinate;
    const std::string& to = to_opensim ? c.coordinate : c.dof;
    for (const char* suffix : {"", "_moment", "_force"}) {
      const int col = t.column(from + suffix);
      if (col < 0) continue;
      t.labels[static_cast<size_t>(col)] = to + suffix;
      if (c.sign < 0) t.values.col(col) *= -1.0;
    }
  }
  return t;
}

}  // namespace

OpenSimGaitModel parse_opensim_gait_model(const std::string& name, const std::string& what) {
  if (name == "gait2392") return OpenSimGaitModel::Gait2392;
  if (name == "rajagopal2015") return OpenSimGaitModel::Rajagopal2015;
  throw InputError(what + ": '" + name + "': choose gait2392 or rajagopal2015 (the OpenSim model whose names to use)");
}

const std::vector<OpenSimCoordinate>& opensim_coordinates(OpenSimGaitModel model) {
  static const std::vector<OpenSimCoordinate> gait2392 = coordinates(OpenSimGaitModel::Gait2392);
  static const std::vector<OpenSimCoordinate> rajagopal = coordinates(OpenSimGaitModel::Rajagopal2015);
  return model == OpenSimGaitModel::Gait2392 ? gait2392 : rajagopal;
}

OpenSimTable to_opensim_names(OpenSimTable table, OpenSimGaitModel model) {
  return rename(std::move(table), model, true);
}

OpenSimTable from_opensim_names(OpenSimTable table, OpenSimGaitModel model) {
  return rename(std::move(table), model, false);
}

}  // namespace bodytwin::calib
