#include "predict/whole_body_lifting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "devices/device_outputs.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"
#include "predict/grip_on_handle.hpp"
#include "predict/whole_body_work.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;
using namespace whole_body;

namespace {

/// Weight of a motor's (τ/τ_max)² in the effort, beside the muscles' a²: small
/// (a motor at its limit costs what a muscle at 3 % activation does), so the
/// optimum is the muscles' as the study's, but unique (without it a motor's
/// torque is free wherever it does not change the activations).
constexpr double kMotorWeight = 1e-3;
/// Hinges of the lumped left/right limbs (the others are the spine's).
constexpr bool kLumped[kHinges] = {true, true, true, false, false, false, true, true, true};

struct BodyOde {
  std::shared_ptr<BodyShared> s;
  int box = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* xdot) const {
    BodyWork<T>& w = s->work.template get<T>();
    if (!load_state(*s, w, box, x, u, p, true) || !accelerations(*s, w)) {
      for (int i = 0; i < kStates; ++i) xdot[i] = T(kNaN);
      return;
    }
    for (int j = 0; j < kHinges; ++j) {
      xdot[j] = x[kHinges + j];
      xdot[kHinges + j] = w.data.qdd[kRoot + j];
    }
  }
};

/// Heel Fz, toe Fz, μFz − Fx, μFz + Fx (all ≥ 0) [N].
struct FootForces {
  std::shared_ptr<BodyShared> s;
  int box = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    BodyWork<T>& w = s->work.template get<T>();
    if (!load_state(*s, w, box, x, u, p, true) || !accelerations(*s, w)) {
      for (int i = 0; i < 4; ++i) out[i] = T(kNaN);
      return;
    }
    const VecX<T>& l = w.cd().lambda;  // heel x, heel z, toe z: the ground's force on the foot
    const T fn = l[1] + l[2];
    out[0] = l[1];
    out[1] = l[2];
    out[2] = T(s->friction) * fn - l[0];
    out[3] = T(s->friction) * fn + l[0];
  }
};

/// "hip" for "hip_flexion_r", "lumbar" for "lumbar_flexion".
std::string joint_name(const std::string& hinge) { return hinge.substr(0, hinge.find("_flexion")); }

const char* const kSegmentParts[] = {"_fx_N", "_fz_N", "_my_Nm", "_normal_N", "_shear_N"};

std::vector<std::string> output_names(const Exoskeleton& exo) {
  std::vector<std::string> out;
  for (const char* h : whole_body_hinges()) out.push_back(joint_name(h) + "_moment_Nm");
  for (const char* n : {"lumbar_extension_moment_Nm", "grip_x_m", "grip_z_m", "heel_fx_N", "heel_fz_N", "toe_fz_N",
                        "grf_x_N", "grf_z_N", "cop_x_m", "root_tx_m", "root_tz_m", "root_tilt_rad"})
    out.push_back(n);
  for (const auto& name : device_output_names(exo)) out.push_back(name);
  for (const auto& seg : exo.segments)
    for (const char* part : kSegmentParts) out.push_back(seg.name + part);
  return out;
}
constexpr int kHumanOutputs = kHinges + 12;

struct BodyOutputs {
  std::shared_ptr<BodyShared> s;
  int box = 0;
  int dim = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    if constexpr (!std::is_same_v<T, double>) {
      for (int i = 0; i < dim; ++i) out[i] = T(0);
    } else {
      BodyWork<double>& w = s->work.d;
      if (!load_state(*s, w, box, x, u, p, false)) {
        for (int i = 0; i < dim; ++i) out[i] = kNaN;
        return;
      }
      const VecX<double> human = w.tau;
      add_exo_torques(s->exo, p, u, w.q, w.qd, w.tau);
      if (!accelerations(*s, w)) {
        for (int i = 0; i < dim; ++i) out[i] = kNaN;
        return;
      }
      const WholeBodyLifter& b = s->body;
      for (int k = 0; k < kHinges; ++k) out[k] = human[b.hinge[k]];
      out[kHinges] = -human[b.lumbar()];
      const VecX<double> l = w.cd().lambda, qdd = w.data.qdd;
      forward_kinematics(w.model, w.data, w.q, w.qd, qdd);
      const Eigen::Vector3d g = point_position(w.data, b.hand_body, b.grip);
      out[kHinges + 1] = g.x();
      out[kHinges + 2] = g.z();
      out[kHinges + 3] = l[0];
      out[kHinges + 4] = l[1];
      out[kHinges + 5] = l[2];
      out[kHinges + 6] = l[0];
      out[kHinges + 7] = l[1] + l[2];
      out[kHinges + 8] = l[2] * (s->toe0.x() - s->heel0.x()) / (l[1] + l[2]);  // from the heel point
      out[kHinges + 9] = w.q[b.root_x];  // the pelvis, which follows the feet (close_loop)
      out[kHinges + 10] = w.q[b.root_z];
      out[kHinges + 11] = w.q[b.root_pitch];
      double* o = out + kHumanOutputs;
      device_outputs(s->exo, s->exo, p, u, w.q, w.qd, o);
      o += device_output_names(s->exo).size();
      const auto wr = interaction_wrenches(s->exo, w.model, w.data, p, u, w.q, w.qd);
      for (size_t k = 0; k < wr.size(); ++k) {
        const ExoSegment& seg = s->exo.segments[k];
        const Vec6<double> at = wrench_about(wr[k], attachment_position(seg, w.data, p));
        const Eigen::Vector3d f_body = w.data.X_0[seg.body].E * Eigen::Vector3d(at.tail<3>());
        *o++ = at[3];
        *o++ = at[5];
        *o++ = at[1];
        *o++ = f_body.x();
        *o++ = f_body.z();
      }
    }
  }
};

}  // namespace

const std::array<const char*, 9>& whole_body_hinges() {
  static const std::array<const char*, 9> names = {"hip_flexion_r",      "knee_flexion_r",   "ankle_flexion_r",
                                                   "lumbar_flexion",     "thoracic_flexion", "neck_flexion",
                                                   "shoulder_flexion_r", "elbow_flexion_r",  "wrist_flexion_r"};
  return names;
}

const std::vector<std::string>& whole_body_lifting_dofs() {
  static const std::vector<std::string> dofs = [] {
    std::vector<std::string> d = {"root_tx", "root_tz", "root_tilt"};
    for (const char* h : whole_body_hinges()) d.push_back(devices::lumped_name(h));
    return d;
  }();
  return dofs;
}

WholeBodyLifter make_whole_body_lifter(const Model& subject, const MuscleSet& set) {
  ReduceOptions ro;
  ro.keep = {"root_tx", "root_tz", "root_tilt"};
  for (const char* h : whole_body_hinges()) ro.keep.push_back(h);
  for (const char* dof : {"hip_flexion_l", "shoulder_flexion_l"})
    ro.remove_bodies.push_back(subject.body_name[subject.require_dof(dof)]);
  WholeBodyLifter out;
  out.reduced = reduce_model(subject, ro);
  Model& m = out.reduced.model;
  out.root_x = m.require_dof("root_tx");
  out.root_z = m.require_dof("root_tz");
  out.root_pitch = m.require_dof("root_tilt");
  // close_loop's closed form: the root's DoFs come first (x, z prismatic
  // along world x, z; a pitch about the pelvis origin), the 9 hinges after.
  const Eigen::Vector3d ax = m.axis[out.root_x], az = m.axis[out.root_z], at = m.axis[out.root_pitch];
  if (m.nv() != kDofs || out.root_x != 0 || out.root_z != 1 || out.root_pitch != 2 ||
      m.joint_type[0] != JointType::Prismatic || m.joint_type[1] != JointType::Prismatic ||
      m.joint_type[2] != JointType::Revolute || !ax.isApprox(Eigen::Vector3d::UnitX()) ||
      !az.isApprox(Eigen::Vector3d::UnitZ()) || std::abs(std::abs(at.y()) - 1) > 1e-12 ||
      !(m.X_tree[0].E * m.X_tree[1].E * m.X_tree[2].E).isIdentity(1e-12))
    throw ModelError("whole-body lifter: the model's root is not the template's (root_tx, root_tz, root_tilt first)");
  for (int k = 0; k < kHinges; ++k) out.hinge[k] = m.require_dof(whole_body_hinges()[k]);
  // Lumped limbs: both sides' inertia on the kept (right) one, named without the side.
  for (int b = 0; b < m.nv(); ++b) {
    int a = b;
    while (a >= 0 && a != out.hinge[0] && a != out.hinge[6]) a = m.parent[a];
    if (a < 0) continue;
    m.I[b] += m.I[b];
    m.body_inertia[b] += m.body_inertia[b];
  }
  for (int k = 0; k < kHinges; ++k) m.dof_name[out.hinge[k]] = lumped_name(m.dof_name[out.hinge[k]]);
  out.foot_body = out.hinge[2];
  for (const char* pt : {"RHEEL_CONTACT", "RTOE_CONTACT"}) {
    const int k = subject.marker_index(pt);
    if (k < 0)
      throw ModelError(std::string("whole-body lifter: the model has no contact marker '") + pt +
                       "'; use a 39-DoF template model");
    const auto& mk = subject.markers[k];
    if (out.reduced.anchor[mk.body] != out.foot_body)
      throw ModelError(std::string("whole-body lifter: marker '") + pt +
                       "' is not on the foot moved by ankle_flexion_r");
    (pt[1] == 'H' ? out.heel : out.toe) = out.reduced.point_in_anchor(mk.body, mk.position);
  }
  const int hand = subject.require_body("hand_r");
  out.hand_body = out.reduced.anchor[hand];
  out.grip = out.reduced.point_in_anchor(hand, subject.I[hand].com());
  out.muscles = without_passive_torques(set);  // why: predict/muscle_drive.hpp
  for (int k = 0; k < kHinges; ++k)
    for (const char* role : {".extensor", ".flexor"}) {
      const std::string name = std::string(whole_body_hinges()[k]) + role;
      const int idx = set.index(name);
      if (idx < 0)
        throw ModelError("whole-body lifter: the muscle set has no muscle '" + name + "'; use a full-body set");
      out.drives.push_back(MuscleDrive{idx, out.hinge[k], kLumped[k] ? 2.0 : 1.0});
    }
  return out;
}

std::string WholeBodyLiftingOptions::validate(const std::map<std::string, std::string>& names) const {
  if (const std::string bad = lifting.validate(names); !bad.empty()) return bad;
  auto name = [&](const std::string& field) {
    const auto it = names.find(field);
    return it == names.end() ? field : it->second;
  };
  if (!(handle[0] > 0 && handle[0] < 1.5 && handle[1] >= 0 && handle[1] < 1.5))
    return name("handle") + ": the box handle must be 0–1.5 m ahead of the heel and 0–1.5 m above the ground";
  if (!(friction >= 0 && friction < 10)) return name("friction") + ": give the friction coefficient, in [0, 10)";
  return "";
}

namespace {

/// State bounds: the model's joint limits for the hinges [rad], rates ±15
/// rad/s (the pelvis pose follows from the legs' angles: close_loop).
void state_bounds(const WholeBodyLifter& b, std::vector<double>& xl, std::vector<double>& xu) {
  const Model& m = b.reduced.model;
  xl.assign(kStates, -15.0);
  xu.assign(kStates, 15.0);
  for (int j = 0; j < kHinges; ++j) {
    xl[j] = std::isfinite(m.q_min[kRoot + j]) ? m.q_min[kRoot + j] : -1.0;
    xu[j] = std::isfinite(m.q_max[kRoot + j]) ? m.q_max[kRoot + j] : 1.0;
  }
}

void add_stages(const std::shared_ptr<BodyShared>& shared, const WholeBodyLiftingOptions& o, LiftingTask& task) {
  Problem& pb = task.problem;
  std::vector<double> xl, xu;
  state_bounds(shared->body, xl, xu);
  const int nu = pb.nu(), nm = static_cast<int>(shared->body.drives.size());
  std::vector<double> ul(nu, 0.0), uu(nu, 1.0);
  actuator_control_bounds(task.exo, ul, uu);
  // The motors' rates: model DoF d ≥ kRoot (a device spans hinges only:
  // whole_body_lifting_task checks) is state kHinges + d − kRoot.
  const PathConstraint power = actuator_power_limits(task.exo, kHinges - kRoot);
  std::vector<std::pair<int, double>> motors;  // control, 1 / torque_max
  for (const auto& a : task.exo.actuators) motors.emplace_back(a.control, 1.0 / a.torque_max);
  const int dim = static_cast<int>(task.output_names.size());
  const char* names[3] = {"bend", "pause", "lift"};
  for (int k = 0; k < 3; ++k) {
    Stage st;
    st.name = names[k];
    st.intervals = o.lifting.intervals[k];
    st.duration = o.lifting.durations[k];
    const int box = k == 2 ? 1 : 0;
    st.dynamics = NodeFunction(kStates, BodyOde{shared, box});
    // The pelvis and the middle trunk, light bodies between the strong hip,
    // lumbar and thoracic muscles, make modes decaying at up to ~1000/s (the
    // muscles' force–velocity slope is their damping): explicit RK4 on the
    // study's grid (sub-steps of 15–28 ms) diverges; SDIRK2 is L-stable.
    st.stiff = true;
    st.lagrange = NodeFunction(1, [nm, motors](const auto&, const auto*, const auto* u, const auto*, auto* l) {
      l[0] = u[0] * u[0];
      for (int j = 1; j < nm; ++j) l[0] += u[j] * u[j];
      for (const auto& [c, scale] : motors) l[0] += kMotorWeight * (u[c] * scale) * (u[c] * scale);
    });
    st.outputs = NodeFunction(dim, BodyOutputs{shared, box, dim});
    st.output_names = task.output_names;
    st.path.push_back(PathConstraint{"foot forces (centre of pressure inside the foot, friction cone)",
                                     NodeFunction(4, FootForces{shared, box}), std::vector<double>(4, 0.0),
                                     std::vector<double>(4, kInf), std::vector<double>(4, 500.0)});
    if (power.g.dim() > 0) st.path.push_back(power);
    // The pause starts on the bend's last node (same state, control and load):
    // its first node would repeat the bend's rows; the lift carries the box,
    // so its foot forces differ, but the motors' power does not.
    for (auto& c : st.path) c.at_first_node = k == 0 || (k == 2 && c.name != power.name);
    st.x_lower = xl;
    st.x_upper = xu;
    if (k == 1)  // pause: the hands hold the box, which rests on the floor, so the body is still
      for (int i = kHinges; i < kStates; ++i) st.x_lower[i] = st.x_upper[i] = 0.0;
    st.u_lower = ul;
    st.u_upper = uu;
    pb.stages.push_back(st);
  }
  // The grip reaches the handle at the bend's end (the pause's first node, the
  // same state). Only there: with the velocities 0 at every node of the pause
  // the body stays where it is, so the grip at a later node would repeat
  // this one up to the interval's tiny motion — a nearly dependent row whose
  // multiplier IPOPT cannot settle (dual infeasibility stalls at ~10).
  pb.point_constraints.push_back(
      PointConstraint{"grip on handle", 1, 0, NodeFunction(2, GripOnHandle<BodyShared>{shared}), {0, 0}, {0, 0}});
  // Upright rest at the start; at the end too, the arm holding the box where it is.
  std::vector<double> rest(kStates, 0.0), end_lo = rest, end_hi = rest;
  for (int k = 6; k < kHinges; ++k) {
    const int j = shared->body.hinge[k] - kRoot;
    end_lo[j] = xl[j];
    end_hi[j] = xu[j];
  }
  pb.bound_state(0, 0, rest, rest);
  pb.bound_state(2, -1, end_lo, end_hi);
}

}  // namespace

LiftingTask whole_body_lifting_task(const WholeBodyLifter& body, const WholeBodyLiftingOptions& o,
                                    const Exoskeleton& exo) {
  if (const std::string bad = o.validate(); !bad.empty()) throw InputError("whole-body lifting task: " + bad);
  LiftingTask task;
  Problem& pb = task.problem;
  task.model = body.reduced.model;
  const Model& m = task.model;
  for (const auto& d : body.drives) pb.control_names.push_back(body.muscles.muscles[d.muscle].params().name);
  task.exo = exo;
  if (!exo.empty()) {
    exo.validate(m);
    if (!exo.cuffs.empty())
      throw InputError("whole-body lifting task: exoskeleton " + exo.name +
                       ": compliant cuffs are not modelled in the whole-body lifter; use attachment rigid, or "
                       "--model-detail spine for the back spring's strap");
    for (const auto& a : exo.actuators)
      for (int d : a.dofs)
        if (d < kRoot)
          throw InputError("whole-body lifting task: exoskeleton " + exo.name + ": a motor on " + m.dof_name[d] +
                           " (the pelvis follows the feet here); span hinges only");
    task.exo.add_to_problem(pb);
  }
  for (int i = kRoot; i < kDofs; ++i) pb.state_names.push_back(m.dof_name[i]);
  for (int i = kRoot; i < kDofs; ++i) pb.state_names.push_back(m.dof_name[i] + "_dot");

  // Held contact points: where the foot's are upright (q = 0).
  DataTpl<double> data(m);
  forward_kinematics(m, data, VecX<double>(VecX<double>::Zero(kDofs)));
  const Eigen::Vector3d heel0 = point_position(data, body.foot_body, body.heel);
  Eigen::Vector3d toe0 = point_position(data, body.foot_body, body.toe);
  const Eigen::Vector3d handle = heel0 + Eigen::Vector3d(o.handle[0], 0, o.handle[1] - heel0.z());
  const Transform<double>& foot = data.X_0[body.foot_body];
  const FootHold hold{foot.pose_rotation(), foot.r, data.X_0[body.root_pitch].r, m.axis[body.root_pitch].y()};
  auto shared = std::make_shared<BodyShared>(
      BodyShared{body, task.exo, heel0, toe0, handle, o.friction, hold,
                 PerScalar<BodyWork>{BodyWork<double>(m, foot_set<double>(body, heel0, toe0)),
                                     BodyWork<Jet>(m.cast<Jet>(), foot_set<Jet>(body, heel0, toe0))}});
  std::array<std::vector<SpatialInertia<double>>, 2> base{m.I, m.I};
  const double e = o.lifting.box_size, mb = o.lifting.box_mass;
  base[1][body.hand_body] +=
      SpatialInertia<double>::from_com(mb, body.grip, Eigen::Matrix3d::Identity() * mb * e * e / 6.0);
  shared->work.d.base = base;
  for (int k = 0; k < 2; ++k)
    for (const auto& I : base[k]) shared->work.j.base[k].push_back(I.template cast<Jet>());

  task.output_names = output_names(task.exo);
  add_stages(shared, o, task);
  pb.state_scale.assign(kStates, 1.0);
  for (int i = kHinges; i < kStates; ++i) pb.state_scale[i] = 3.0;
  for (const auto& [name, v] : task.exo.design_values())
    if (v->optimise) task.guess.parameters.push_back(v->value);
  body_guess(*shared, o, pb.nu(), task.guess);
  return task;
}

SolverOptions whole_body_solver_options(SolverOptions base) {
  base.hessian = HessianApproximation::BlockSr1;
  base.integrator.substeps = 2;
  return base;
}

WholeBodyLiftingReport whole_body_lifting_report(const LiftingTask& task, const Solution& sol) {
  WholeBodyLiftingReport r;
  r.common = lifting_report(task, sol);
  auto col = [&](const std::string& name) {
    return static_cast<int>(std::find(task.output_names.begin(), task.output_names.end(), name) -
                            task.output_names.begin());
  };
  const int hz = col("heel_fz_N"), tz = col("toe_fz_N"), gz = col("grf_z_N"), cop = col("cop_x_m");
  r.min_normal_force = kInf;
  r.cop_min = kInf;
  r.cop_max = -kInf;
  for (const auto& seg : task.exo.segments) r.cuff_peaks.push_back({seg.name, {0, 0, 0}});
  for (const auto& st : sol.stages)
    for (const auto& o : st.outputs) {
      r.min_normal_force = std::min({r.min_normal_force, o[hz], o[tz]});
      r.cop_min = std::min(r.cop_min, o[cop]);
      r.cop_max = std::max(r.cop_max, o[cop]);
      r.peak_grf_z = std::max(r.peak_grf_z, o[gz]);
      for (auto& [name, peak] : r.cuff_peaks) {
        const double v[3] = {o[col(name + "_normal_N")], o[col(name + "_shear_N")], o[col(name + "_my_Nm")]};
        for (int i = 0; i < 3; ++i) peak[i] = std::max(peak[i], std::abs(v[i]));
      }
    }
  return r;
}

}  // namespace bodytwin::predict
