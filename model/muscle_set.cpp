#include "model/muscle_set.hpp"

#include <cmath>
#include <set>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "model/torque_muscle_data.hpp"

namespace bodytwin {

namespace {

using nlohmann::json;

/// One DoF of the template and where its pair comes from. `set` empty = unit.
struct PairSpec {
  std::string dof;
  std::string neg_role, pos_role;
  std::string set;                     ///< data set of both muscles ("" = unit)
  std::string neg_muscle, pos_muscle;  ///< names in that set
};

std::vector<PairSpec> fullbody_pairs(const std::string& leg_set) {
  std::vector<PairSpec> v;
  for (const std::string j : {"lumbar", "thoracic", "neck"}) {
    const std::string set = j == "lumbar" ? "gymnast" : "lifting2017";
    v.push_back({j + "_flexion", "extensor", "flexor", set, j + "_extension", j + "_flexion"});
    v.push_back({j + "_bending", "left", "right", "", "", ""});
    v.push_back({j + "_rotation", "right", "left", "", "", ""});
  }
  for (const std::string x : {"_l", "_r"}) {
    v.push_back(
        {"shoulder_flexion" + x, "extensor", "flexor", "lifting2017", "shoulder_extension", "shoulder_flexion"});
    v.push_back({"shoulder_adduction" + x, "abductor", "adductor", "", "", ""});
    v.push_back({"shoulder_rotation" + x, "external", "internal", "", "", ""});
    v.push_back({"elbow_flexion" + x, "extensor", "flexor", "lifting2017", "elbow_extension", "elbow_flexion"});
    v.push_back({"pronation" + x, "supinator", "pronator", "", "", ""});
    v.push_back({"wrist_flexion" + x, "extensor", "flexor", "lifting2017", "wrist_extension", "wrist_flexion"});
  }
  for (const std::string x : {"_l", "_r"}) {
    v.push_back({"hip_flexion" + x, "extensor", "flexor", leg_set, "hip_extension", "hip_flexion"});
    v.push_back({"hip_adduction" + x, "abductor", "adductor", "", "", ""});
    v.push_back({"hip_rotation" + x, "external", "internal", "", "", ""});
    v.push_back({"knee_flexion" + x, "extensor", "flexor", leg_set, "knee_extension", "knee_flexion"});
    v.push_back({"ankle_flexion" + x, "extensor", "flexor", leg_set, "ankle_extension", "ankle_flexion"});
    v.push_back({"ankle_inversion" + x, "evertor", "invertor", "", "", ""});
  }
  return v;
}

const char* active_name(ActiveCurveKind k) { return k == ActiveCurveKind::Anderson ? "anderson" : "gaussian"; }

json params_to_json(const TorqueMuscleParams& p) {
  json m;
  m["name"] = p.name;
  m["dof"] = p.dof;
  m["source"] = p.source;
  m["tau_iso_Nm"] = p.tau_iso;
  m["omega_max_rad_s"] = p.omega_max;
  m["angle_offset_rad"] = p.angle_offset;
  m["angle_sign"] = p.angle_sign;
  m["torque_sign"] = p.torque_sign;
  m["active"] = {{"type", active_name(p.active)}, {"theta_peak_rad", p.theta_peak}};
  m["active"][p.active == ActiveCurveKind::Anderson ? "c2_per_rad" : "sigma_rad"] = p.active_width;
  m["active_angle_scale"] = p.active_angle_scale;
  m["velocity"] = {{"tv_eccentric", p.tv_eccentric}, {"tv_half", p.tv_half}};
  if (p.passive == PassiveCurveKind::None)
    m["passive"] = {{"type", "none"}};
  else if (p.passive == PassiveCurveKind::Anderson)
    m["passive"] = {
        {"type", "anderson"}, {"b_Nm", p.passive_b}, {"k_per_rad", p.passive_k}, {"tau_ref_Nm", p.passive_tau_ref}};
  else
    m["passive"] = {
        {"type", "angles"}, {"theta_zero_rad", p.passive_theta_zero}, {"theta_one_rad", p.passive_theta_one}};
  m["passive_angle_shift_rad"] = p.passive_angle_shift;
  m["damping"] = p.damping;
  m["blend"] = {{"active", p.active_blend}, {"velocity", p.velocity_blend}, {"passive", p.passive_blend}};
  return m;
}

/// Reads a required number / string at `key` of `obj`; errors name the item.
double number(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number())
    throw ParseError(where, std::string("missing or non-numeric '") + key + "'");
  return obj[key].get<double>();
}
std::string text(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_string())
    throw ParseError(where, std::string("missing or non-string '") + key + "'");
  return obj[key].get<std::string>();
}
int sign(const json& obj, const char* key, const std::string& where) {
  const double v = number(obj, key, where);
  if (v != 1 && v != -1) throw ParseError(where, std::string("'") + key + "' must be 1 or -1");
  return static_cast<int>(v);
}

TorqueMuscleParams params_from_json(const json& m, const std::string& where) {
  TorqueMuscleParams p;
  p.name = text(m, "name", where);
  const std::string w = where + " '" + p.name + "'";
  p.dof = text(m, "dof", w);
  p.source = m.contains("source") && m["source"].is_string() ? m["source"].get<std::string>() : "";
  p.tau_iso = number(m, "tau_iso_Nm", w);
  p.omega_max = number(m, "omega_max_rad_s", w);
  p.angle_offset = number(m, "angle_offset_rad", w);
  p.angle_sign = sign(m, "angle_sign", w);
  p.torque_sign = sign(m, "torque_sign", w);
  const json& a = m.contains("active") ? m["active"] : json();
  const std::string at = text(a, "type", w + " active");
  if (at == "anderson") {
    p.active = ActiveCurveKind::Anderson;
    p.active_width = number(a, "c2_per_rad", w + " active");
  } else if (at == "gaussian") {
    p.active = ActiveCurveKind::Gaussian;
    p.active_width = number(a, "sigma_rad", w + " active");
  } else {
    throw ParseError(w, "active type '" + at + "' is not anderson or gaussian");
  }
  p.theta_peak = number(a, "theta_peak_rad", w + " active");
  p.active_angle_scale = number(m, "active_angle_scale", w);
  const json& v = m.contains("velocity") ? m["velocity"] : json();
  p.tv_eccentric = number(v, "tv_eccentric", w + " velocity");
  p.tv_half = number(v, "tv_half", w + " velocity");
  const json& ps = m.contains("passive") ? m["passive"] : json();
  const std::string pt = text(ps, "type", w + " passive");
  if (pt == "none") {
    p.passive = PassiveCurveKind::None;
  } else if (pt == "anderson") {
    p.passive = PassiveCurveKind::Anderson;
    p.passive_b = number(ps, "b_Nm", w + " passive");
    p.passive_k = number(ps, "k_per_rad", w + " passive");
    p.passive_tau_ref = number(ps, "tau_ref_Nm", w + " passive");
  } else if (pt == "angles") {
    p.passive = PassiveCurveKind::Angles;
    p.passive_theta_zero = number(ps, "theta_zero_rad", w + " passive");
    p.passive_theta_one = number(ps, "theta_one_rad", w + " passive");
  } else {
    throw ParseError(w, "passive type '" + pt + "' is not none, anderson or angles");
  }
  p.passive_angle_shift = number(m, "passive_angle_shift_rad", w);
  p.damping = number(m, "damping", w);
  const json& b = m.contains("blend") ? m["blend"] : json();
  p.active_blend = number(b, "active", w + " blend");
  p.velocity_blend = number(b, "velocity", w + " blend");
  p.passive_blend = number(b, "passive", w + " blend");
  return p;
}

}  // namespace

int MuscleSet::index(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (muscles[i].name() == name) return i;
  return -1;
}

void MuscleSet::validate() const {
  std::set<std::string> seen;
  for (const auto& m : muscles) {
    if (m.name().empty()) throw ModelError("muscle set: a muscle has no name");
    if (!seen.insert(m.name()).second) throw ModelError("muscle set: muscle name '" + m.name() + "' is used twice");
    if (m.params().dof.empty()) throw ModelError("muscle set: muscle '" + m.name() + "' names no DoF");
  }
  const std::string a = activation.validate();
  if (!a.empty()) throw ModelError("muscle set: " + a);
}

std::string FullBodyMuscleOptions::validate() const {
  if (!(std::isfinite(mass_kg) && mass_kg > 0)) return "--mass: subject mass must be positive [kg]";
  if (!(std::isfinite(height_m) && height_m > 0)) return "--height: subject height must be positive [m]";
  if (leg_set != "anderson2007" && leg_set != "gymnast") return "--leg-set: use anderson2007 or gymnast";
  if (!(std::isfinite(unit_tau_iso) && unit_tau_iso > 0)) return "--unit-tau-iso must be positive [N·m]";
  if (!(std::isfinite(unit_omega_max) && unit_omega_max > 0)) return "--unit-omega-max must be positive [rad/s]";
  return activation.validate();
}

MuscleSet fullbody_muscle_set(const FullBodyMuscleOptions& o) {
  const std::string err = o.validate();
  if (!err.empty()) throw InputError(err);
  MuscleSet set;
  set.activation = o.activation;
  set.subject_mass = o.mass_kg;
  set.subject_height = o.height_m;
  for (const PairSpec& ps : fullbody_pairs(o.leg_set)) {
    for (int k = 0; k < 2; ++k) {
      const bool neg = k == 0;
      TorqueMuscleParams p;
      if (ps.set.empty()) {
        p = muscle_from_data_set("unit", neg ? "extensor" : "flexor", o.mass_kg, o.height_m);
        p.tau_iso = o.unit_tau_iso;
        p.omega_max = o.unit_omega_max;
      } else {
        p = muscle_from_data_set(ps.set, neg ? ps.neg_muscle : ps.pos_muscle, o.mass_kg, o.height_m);
      }
      // The data sets give extensors sτ = −1 and flexors +1 in Anderson's
      // flexion-positive angles, which are the template's (file comment).
      p.torque_sign = neg ? -1 : 1;
      p.angle_sign = 1;
      p.angle_offset = 0;
      p.dof = ps.dof;
      p.name = ps.dof + "." + (neg ? ps.neg_role : ps.pos_role);
      set.muscles.emplace_back(p);
    }
  }
  set.validate();
  return set;
}

json muscle_set_to_json(const MuscleSet& set) {
  json j;
  j["format"] = "bodytwin-muscles";
  j["version"] = 1;
  j["subject"] = {{"mass_kg", set.subject_mass}, {"height_m", set.subject_height}};
  j["activation"] = {
      {"tca_s", set.activation.tca}, {"tcd_s", set.activation.tcd}, {"smooth_width", set.activation.smooth_width}};
  j["muscles"] = json::array();
  for (const auto& m : set.muscles) j["muscles"].push_back(params_to_json(m.params()));
  return j;
}

MuscleSet muscle_set_from_json(const json& j, const std::string& where) {
  if (!j.is_object() || !j.contains("format") || j["format"] != "bodytwin-muscles")
    throw ParseError(where, "not a bodytwin muscle file (\"format\": \"bodytwin-muscles\" missing)");
  if (number(j, "version", where) != 1) throw ParseError(where, "unsupported version; this bodytwin reads version 1");
  MuscleSet set;
  const json& s = j.contains("subject") ? j["subject"] : json();
  set.subject_mass = number(s, "mass_kg", where + ": subject");
  set.subject_height = number(s, "height_m", where + ": subject");
  const json& a = j.contains("activation") ? j["activation"] : json();
  set.activation.tca = number(a, "tca_s", where + ": activation");
  set.activation.tcd = number(a, "tcd_s", where + ": activation");
  set.activation.smooth_width = number(a, "smooth_width", where + ": activation");
  if (!j.contains("muscles") || !j["muscles"].is_array()) throw ParseError(where, "'muscles' must be an array");
  for (size_t i = 0; i < j["muscles"].size(); ++i) {
    const std::string w = where + ": muscles[" + std::to_string(i) + "]";
    const TorqueMuscleParams p = params_from_json(j["muscles"][i], w);
    const std::string err = p.validate();
    if (!err.empty()) throw ParseError(w, err);
    try {
      set.muscles.emplace_back(p);
    } catch (const ModelError& e) {
      throw ParseError(w, e.what());
    }
  }
  try {
    set.validate();
  } catch (const ModelError& e) {
    throw ParseError(where, e.what());
  }
  return set;
}

void save_muscle_set(const MuscleSet& set, const std::string& path, const std::vector<std::string>& inputs) {
  write_file_atomic(path, muscle_set_to_json(set).dump(2) + "\n", inputs);
}

MuscleSet load_muscle_set(const std::string& path) {
  const std::string text_content = read_file(path);
  json j;
  try {
    j = json::parse(text_content);
  } catch (const json::parse_error& e) {
    throw ParseError(path, std::string("invalid JSON at byte ") + std::to_string(e.byte) + "; fix the file");
  }
  return muscle_set_from_json(j, path);
}

std::string muscle_set_path_for_urdf(const std::string& urdf_path) {
  const std::string ext = ".urdf";
  std::string base = urdf_path;
  if (base.size() >= ext.size() && base.compare(base.size() - ext.size(), ext.size(), ext) == 0)
    base.resize(base.size() - ext.size());
  return base + ".muscles.json";
}

std::vector<int> muscle_dofs(const MuscleSet& set, const std::vector<std::string>& dof_names) {
  std::vector<int> dofs;
  for (const auto& m : set.muscles) {
    int found = -1;
    for (size_t i = 0; i < dof_names.size(); ++i)
      if (dof_names[i] == m.params().dof) found = static_cast<int>(i);
    if (found < 0)
      throw ModelError("muscle '" + m.name() + "' acts on DoF '" + m.params().dof +
                       "', which the model does not have; rebuild the muscle set for this model");
    dofs.push_back(found);
  }
  return dofs;
}

void check_muscle_sizes(const MuscleSet& set, const std::vector<int>& dofs, long nq, long nqd, long na, long ntau) {
  if (static_cast<int>(dofs.size()) != set.size())
    throw InputError("muscle torques: " + std::to_string(dofs.size()) + " DoF indices for " +
                     std::to_string(set.size()) + " muscles; call muscle_dofs() for this set");
  if (nq != ntau || nqd != ntau)
    throw InputError("muscle torques: q, qdot and tau must have the model's size nv (got " + std::to_string(nq) + ", " +
                     std::to_string(nqd) + ", " + std::to_string(ntau) + ")");
  if (na != set.size())
    throw InputError("muscle torques: " + std::to_string(na) + " activations for " + std::to_string(set.size()) +
                     " muscles");
  for (int d : dofs)
    if (d < 0 || d >= ntau) throw InputError("muscle torques: DoF index " + std::to_string(d) + " is out of range");
}

void evaluate_muscle_set(const MuscleSet& set, const std::vector<int>& dofs, const VecX<double>& q,
                         const VecX<double>& qdot, const VecX<double>& activation, MuscleSetEval& out) {
  const long nv = q.size();
  if (out.tau.size() != nv) {
    out.tau.resize(nv);
    out.dtau_dq.resize(nv);
    out.dtau_dqdot.resize(nv);
  }
  if (out.dtau_da.size() != set.size()) out.dtau_da.resize(set.size());
  check_muscle_sizes(set, dofs, q.size(), qdot.size(), activation.size(), out.tau.size());
  out.tau.setZero();
  out.dtau_dq.setZero();
  out.dtau_dqdot.setZero();
  for (int m = 0; m < set.size(); ++m) {
    const int i = dofs[m];
    const TorqueMuscleEval e = set.muscles[m].evaluate(q[i], qdot[i], activation[m]);
    out.tau[i] += e.joint_torque;
    out.dtau_dq[i] += e.dtau_dq;
    out.dtau_dqdot[i] += e.dtau_dqdot;
    out.dtau_da[m] = e.dtau_da;
  }
}

}  // namespace bodytwin
