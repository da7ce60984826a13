#include "devices/catalogue.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::devices {

namespace {

std::string number(double v) { return format_significant(v, 6); }

/// The trunk frame of the back spring: behind the spine at mid-back [m, trunk
/// body frame], a 0.4 m tall, 0.3 m wide plate, I = m(h² + w²)/12 about each
/// axis (the order of magnitude of a Laevo frame).
const Eigen::Vector3d kTrunkFrameOrigin{-0.15, 0.0, 0.15};
Eigen::Matrix3d plate_inertia(double mass, double h, double w) {
  return Eigen::Matrix3d::Identity() * mass * (h * h + w * w) / 12.0;
}

ExoSegment segment_at(const std::string& name, int body, const Eigen::Vector3d& origin, double mass,
                      const Eigen::Matrix3d& inertia) {
  ExoSegment s;
  s.name = name;
  s.body = body;
  for (int a = 0; a < 3; ++a) s.attachment[a] = DesignValue::fixed(origin[a]);
  s.mass = mass;
  s.inertia_com = inertia;
  return s;
}

void build_back_spring(const DeviceDescription& d, const Model& m, Exoskeleton& exo) {
  const int lumbar = m.require_dof("lumbar_flexion"), thoracic = m.require_dof("thoracic_flexion");
  exo.segments.push_back(segment_at("exo_trunk_frame", thoracic, kTrunkFrameOrigin, d.mass,
                                    plate_inertia(d.mass, 0.4, 0.3)));  // body i carries DoF i
  ExoSpring spring;
  spring.name = "back_spring";
  spring.dofs = {lumbar, thoracic};
  spring.body = thoracic;
  spring.stiffness = d.stiffness;
  spring.rest_angle = d.rest_angle;
  exo.springs.push_back(spring);
  if (d.attachment == Attachment::Compliant) {
    // Quasi-static strap: no DoFs of its own; the task solves its deflection
    // (predict/lifting.hpp).
    ExoCuff cuff;
    cuff.name = "trunk_cuff";
    cuff.segment = static_cast<int>(exo.segments.size()) - 1;
    cuff.stiffness = DesignValue::fixed(d.cuff_stiffness);
    cuff.rotational_stiffness = DesignValue::fixed(d.cuff_rotational_stiffness);
    exo.cuffs.push_back(cuff);
  }
}

/// The DoF that moves `side`'s copy of `dof_prefix` ("hip_flexion", "l"):
/// its own, or in a model that lumps both sides the lumped DoF (named without
/// the side: each side's part then acts on it, so the pair's torque is twice one's).
int sided_dof(const Model& m, const std::string& dof_prefix, const std::string& side) {
  const int own = m.dof_index(dof_prefix + "_" + side);
  if (own >= 0) return own;
  const int lumped = m.dof_index(dof_prefix);
  return lumped >= 0 ? lumped : m.require_dof(dof_prefix + "_" + side);
}

/// A spring across `dof_prefix`_l and _r each, sharing one design ("<group>.*"),
/// pushing on a segment at the joint centre of the DoF's child body.
void build_sided_springs(const DeviceDescription& d, const Model& m, Exoskeleton& exo, const std::string& dof_prefix,
                         const std::string& group, const std::string& segment_prefix, double inertia_per_kg) {
  for (const char* side : {"l", "r"}) {
    const int dof = sided_dof(m, dof_prefix, side);
    exo.segments.push_back(segment_at(segment_prefix + "_" + side, dof, Eigen::Vector3d::Zero(), d.mass,
                                      Eigen::Matrix3d::Identity() * d.mass * inertia_per_kg));
    ExoSpring spring;
    spring.name = group + "_" + side;
    spring.group = group;
    spring.dofs = {dof};
    spring.body = dof;
    spring.segment = static_cast<int>(exo.segments.size()) - 1;
    spring.stiffness = d.stiffness;
    spring.rest_angle = d.rest_angle;
    spring.clutch_body = d.clutch ? dof : -1;  // the foot: engaged while it is on the ground
    exo.springs.push_back(spring);
  }
}

void build_ankle_spring(const DeviceDescription& d, const Model& m, Exoskeleton& exo) {
  build_sided_springs(d, m, exo, "ankle_flexion", "ankle_spring", "exo_foot", 0.01);  // ~ a 0.3 m plate
}

/// The thigh cuff of the hip devices: 0.2 m below the hip joint centre on the
/// thigh's axis (thigh body frame), a 0.2 m cuff (I ≈ m·0.0067 m²).
const Eigen::Vector3d kThighCuffOrigin{0.0, 0.0, -0.2};

/// A hip device's frame: a thigh bar + cuff per side (on the lumped thigh in
/// a lumped model) and, where the model moves the spine, a trunk bar + cuff
/// on the thorax (the trunk frame's place) and a pelvis module with the
/// hinges (2·mass: it carries both hips' drives) on the pelvis. Returns the
/// DoFs each side's part spans: hip_flexion_<side> plus the spine DoFs the
/// model moves (between trunk and thigh cuffs: the angle between trunk and
/// thigh is their sum, hip flexion being about −y and trunk flexion about +y;
/// with the spine locked, as in walking, trunk to thigh is pelvis to thigh).
struct HipFrame {
  std::array<std::vector<int>, 2> dofs;
  std::array<int, 2> thigh_segment{-1, -1};
  int trunk_segment = -1;  ///< -1 when the model does not move the spine
  /// Side s's part pushes on the trunk cuff and the thigh cuff takes the
  /// reaction; without the spine it pushes on the thigh cuff alone.
  template <typename Part>
  void attach(Part& part, int s) const {
    part.dofs = dofs[s];
    part.body = dofs[s].back();
    part.segment = trunk_segment >= 0 ? trunk_segment : thigh_segment[s];
    part.reaction_segment = trunk_segment >= 0 ? thigh_segment[s] : -1;
  }
};
HipFrame build_hip_frame(const DeviceDescription& d, const Model& m, Exoskeleton& exo) {
  HipFrame f;
  const int lumbar = m.dof_index("lumbar_flexion"), thoracic = m.dof_index("thoracic_flexion");
  const int pelvis = m.dof_index("root_tilt");
  if (thoracic >= 0) {
    exo.segments.push_back(
        segment_at("exo_trunk", thoracic, kTrunkFrameOrigin, d.mass, plate_inertia(d.mass, 0.4, 0.3)));
    f.trunk_segment = static_cast<int>(exo.segments.size()) - 1;
  }
  if (pelvis >= 0 && thoracic >= 0)
    exo.segments.push_back(segment_at("exo_pelvis_module", pelvis, Eigen::Vector3d(-0.12, 0.0, 0.05), 2 * d.mass,
                                      plate_inertia(2 * d.mass, 0.2, 0.35)));
  const char* sides[2] = {"l", "r"};
  for (int s = 0; s < 2; ++s) {
    const int hip = sided_dof(m, "hip_flexion", sides[s]);
    exo.segments.push_back(segment_at(std::string("exo_thigh_") + sides[s], hip, kThighCuffOrigin, d.mass,
                                      Eigen::Matrix3d::Identity() * d.mass * 0.0067));
    f.thigh_segment[s] = static_cast<int>(exo.segments.size()) - 1;
    f.dofs[s] = {hip};
    for (int i : {lumbar, thoracic})
      if (i >= 0 && thoracic >= 0) f.dofs[s].push_back(i);
  }
  return f;
}

/// A spring per side across its HipFrame DoFs, one shared design.
void add_hip_springs(const DeviceDescription& d, const HipFrame& f, Exoskeleton& exo) {
  const char* sides[2] = {"l", "r"};
  for (int s = 0; s < 2; ++s) {
    ExoSpring spring;
    spring.name = std::string("hip_spring_") + sides[s];
    spring.group = "hip_spring";
    f.attach(spring, s);
    spring.stiffness = d.stiffness;
    spring.rest_angle = d.rest_angle;
    exo.springs.push_back(spring);
  }
}

void build_hip_spring(const DeviceDescription& d, const Model& m, Exoskeleton& exo) {
  add_hip_springs(d, build_hip_frame(d, m, exo), exo);
}

/// Motors across each hip between the trunk and thigh cuffs (the SPEXOR
/// design of the lifting study), with a parallel spring per side when the
/// description's stiffness is optimised or > 0.
void build_hip_motor(const DeviceDescription& d, const Model& m, Exoskeleton& exo) {
  const HipFrame f = build_hip_frame(d, m, exo);
  const char* sides[2] = {"l", "r"};
  for (int s = 0; s < 2; ++s) {
    ExoActuator a;
    a.name = std::string("hip_motor_") + sides[s];
    f.attach(a, s);
    a.torque_max = d.torque_max;
    a.power_max = d.power_max;
    exo.actuators.push_back(a);
  }
  if (d.stiffness.optimise || d.stiffness.value > 0) add_hip_springs(d, f, exo);
}

std::vector<DeviceType> make_catalogue() {
  std::vector<DeviceType> c;
  DeviceDescription back;
  back.type = "back-spring";
  back.stiffness = DesignValue::free(100.0, 0.0, 400.0);
  back.rest_angle = DesignValue::free(0.3, -1.0, 2.0);
  back.mass = 2.0;
  c.push_back({"back-spring",
               "spring from the thigh cuffs to a trunk frame, across lumbar and thoracic flexion",
               {"lumbar_flexion", "thoracic_flexion"},
               back,
               &build_back_spring});
  DeviceDescription ankle;
  ankle.type = "ankle-spring";
  ankle.stiffness = DesignValue::free(50.0, 0.0, 400.0);
  ankle.rest_angle = DesignValue::free(0.0, -0.3, 0.3);
  ankle.clutch = true;
  c.push_back({"ankle-spring",
               "a clutched spring at each ankle, engaged while its foot is on the ground",
               {"ankle_flexion_l", "ankle_flexion_r"},
               ankle,
               &build_ankle_spring});
  DeviceDescription hip;
  hip.type = "hip-spring";
  hip.stiffness = DesignValue::free(30.0, 0.0, 300.0);
  hip.rest_angle = DesignValue::free(0.0, -0.5, 0.5);
  c.push_back({"hip-spring",
               "a spring at each hip, from the trunk (or pelvis, spine locked) to a thigh cuff",
               {"hip_flexion_l", "hip_flexion_r"},
               hip,
               &build_hip_spring});
  DeviceDescription motor;
  motor.type = "hip-motor";
  motor.stiffness = DesignValue::fixed(0.0);
  motor.rest_angle = DesignValue::fixed(0.0);
  motor.mass = 1.0;
  c.push_back({"hip-motor",
               "a torque- and power-limited motor at each hip, from a trunk cuff to a thigh cuff (SPEXOR)",
               {"hip_flexion_l", "hip_flexion_r", "lumbar_flexion", "thoracic_flexion"},
               motor,
               &build_hip_motor});
  return c;
}

}  // namespace

const char* to_string(Attachment a) { return a == Attachment::Rigid ? "rigid" : "compliant"; }

bool parse_attachment(const std::string& name, Attachment& out) {
  for (Attachment a : {Attachment::Rigid, Attachment::Compliant})
    if (name == to_string(a)) {
      out = a;
      return true;
    }
  return false;
}

const std::vector<DeviceType>& device_catalogue() {
  static const std::vector<DeviceType> catalogue = make_catalogue();
  return catalogue;
}

std::string device_names() {
  std::string s;
  for (const auto& t : device_catalogue()) s += (s.empty() ? "" : ", ") + t.name;
  return s;
}

const DeviceType* find_device(const std::string& type) {
  for (const auto& t : device_catalogue())
    if (t.name == type) return &t;
  return nullptr;
}

DeviceDescription describe(const std::string& type) {
  const DeviceType* t = find_device(type);
  if (!t) throw InputError("exoskeleton device '" + type + "' is not in the catalogue; use one of: " + device_names());
  return t->defaults;
}

std::vector<std::string> devices_fitting(const std::vector<std::string>& dofs) {
  std::vector<std::string> out;
  auto has = [&](const std::string& d) {
    return std::find(dofs.begin(), dofs.end(), d) != dofs.end() ||
           std::find(dofs.begin(), dofs.end(), lumped_name(d)) != dofs.end();
  };
  for (const auto& t : device_catalogue())
    if (std::all_of(t.spans.begin(), t.spans.end(), has)) out.push_back(t.name);
  return out;
}

std::string lumped_name(const std::string& dof) {
  const size_t n = dof.size();
  if (n > 2 && dof[n - 2] == '_' && (dof[n - 1] == 'l' || dof[n - 1] == 'r')) return dof.substr(0, n - 2);
  return dof;
}

std::string missing_dofs(const DeviceType& type, const Model& model) {
  std::string missing;
  for (const auto& dof : type.spans)
    if (model.dof_index(dof) < 0 && model.dof_index(lumped_name(dof)) < 0)
      missing += (missing.empty() ? "" : ", ") + dof;
  return missing;
}

std::string DeviceDescription::validate(const std::map<std::string, std::string>& names) const {
  auto name = [&](const std::string& field) {
    const auto it = names.find(field);
    return it == names.end() ? field : it->second;
  };
  if (!find_device(type))
    return name("type") + ": '" + type + "' is not in the catalogue; use one of: " + device_names();
  if (!(mass >= 0 && std::isfinite(mass)))
    return name("mass") + ": " + number(mass) + " kg; give the device's segment mass, >= 0 kg";
  for (const auto& [field, v] : {std::pair<const char*, const DesignValue*>{"stiffness", &stiffness},
                                 std::pair<const char*, const DesignValue*>{"rest_angle", &rest_angle}})
    if (v->optimise && !(v->lower <= v->value && v->value <= v->upper))
      return name(field) + ": the guess " + number(v->value) + " is outside the bounds [" + number(v->lower) + ", " +
             number(v->upper) + "]; give lower <= guess <= upper";
  if (type == "hip-motor") {
    if (!(torque_max > 0 && torque_max <= 1000))
      return name("torque_max") + ": " + number(torque_max) +
             " N·m is outside (0, 1000]; give each motor's peak torque";
    if (!(power_max > 0))
      return name("power_max") + ": " + number(power_max) + " W; give each motor's power limit > 0 W";
  }
  if (!(stiffness.least() >= 0))
    return name("stiffness") + ": the spring stiffness must be >= 0 N·m/rad (its lower bound too, if optimised)";
  if (attachment == Attachment::Rigid) return "";
  if (type != "back-spring")
    return name("attachment") + ": a compliant attachment is available for back-spring only; use rigid";
  if (!(mass > 0)) return name("mass") + ": a compliant attachment needs a device frame with mass > 0 kg";
  // Upper limits: far stiffer than any strap (a typo, not a study); beyond them the attachment is rigid.
  for (const auto& [field, value, hi, unit] :
       {std::tuple<const char*, double, double, const char*>{"cuff_stiffness", cuff_stiffness, 1e6, "N/m"},
        std::tuple<const char*, double, double, const char*>{"cuff_rotational_stiffness", cuff_rotational_stiffness,
                                                             1e5, "N·m/rad"}})
    if (!(value > 0 && value <= hi))
      return name(field) + ": " + number(value) + " " + unit + " is outside (0, " + number(hi) +
             "]; give the strap's stiffness (> 0) in " + unit;
  return "";
}

Exoskeleton build_exoskeleton(const std::vector<DeviceDescription>& devices, const Model& model,
                              const std::string& task) {
  Exoskeleton exo;
  for (const auto& d : devices) {
    if (const std::string bad = d.validate(); !bad.empty()) throw InputError("exoskeleton " + d.type + ": " + bad);
    const DeviceType& type = *find_device(d.type);
    if (const std::string missing = missing_dofs(type, model); !missing.empty())
      throw ModelError("exoskeleton " + d.type + ": the " + task + " model has no " + missing +
                       ", which the device spans; use a device whose joints the task moves");
    type.build(d, model, exo);
    exo.name += (exo.name.empty() ? "" : "+") + d.type;
  }
  exo.validate(model);
  return exo;
}

}  // namespace bodytwin::devices
