#include "predict/lifting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "devices/device_outputs.hpp"
#include "model/aba.hpp"
#include "model/kinematics.hpp"
#include "model/rnea.hpp"
#include "predict/grip_on_handle.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;

namespace {

constexpr int kHuman = 2;  ///< human DoFs (lumbar, thoracic)

template <typename T>
struct LiftWork {
  LiftWork(const ModelTpl<T>& m, std::array<std::vector<SpatialInertia<T>>, 2> b)
      : model(m), data(model), q(m.nv()), qd(m.nv()), tau(m.nv()), base(std::move(b)) {}
  ModelTpl<T> model;
  DataTpl<T> data;
  VecX<T> q, qd, tau;
  std::array<std::vector<SpatialInertia<T>>, 2> base;  ///< human inertias without / with the box
};

template <typename T>
std::array<std::vector<SpatialInertia<T>>, 2> cast_bases(const std::array<std::vector<SpatialInertia<double>>, 2>& b) {
  std::array<std::vector<SpatialInertia<T>>, 2> out;
  for (int k = 0; k < 2; ++k)
    for (const auto& I : b[k]) out[k].push_back(I.template cast<T>());
  return out;
}

struct LiftShared {
  SagittalLifter body;
  Exoskeleton exo;
  Eigen::Vector3d handle;  ///< [m, world] box handle
  PerScalar<LiftWork> work;
  template <typename T>
  void load_positions(LiftWork<T>& w, const T* x) const {  // for GripOnHandle: x = [q; q̇]
    for (int i = 0; i < kHuman; ++i) w.q[i] = x[i];
  }
  /// Quasi-static strap (compliant attachment): the device's frame alone (no
  /// springs: its Newton–Euler load on the trunk), and the DoFs from the fixed
  /// pelvis to the trunk (their accelerations sum to the trunk's about y).
  bool strap = false;
  Exoskeleton frame;
  std::vector<int> trunk_chain;
};

/// Loads q, q̇ and the muscle generalized forces into the workspace. Returns
/// false for a non-finite state (IPOPT trial points can diverge; the muscle
/// curves must not be evaluated at NaN — the integrator then reports the
/// evaluation as failed).
template <typename T>
bool load_state(LiftShared& s, LiftWork<T>& w, int box, const T* x, const T* u, const T* p) {
  apply_segment_inertias(s.exo, w.base[box], p, w.model);
  return load_driven_state(s.body.drives, s.body.muscles, kHuman, x, u, p, w.q, w.qd, w.tau);
}

/// The back spring's torque and the strap's tilt δθ with a quasi-static strap
/// (see lifting.hpp): the frame's moment balance −k_r δθ + τ = I α with the
/// spring's torque τ = b − k δθ (b: its torque at δθ = 0, as if rigid) and
/// the trunk's angular acceleration α = α0 + c τ (α0 without the spring, c its
/// response to a unit spring torque): a 2×2 linear system, solved in closed
/// form. Statics: α0 = c = 0, τ = k_r b / (k_r + k), the series spring.
template <typename T>
std::array<T, 2> strap_tilt(const T& b, const T& k, const T& kr, double inertia, const T& alpha0, const T& c) {
  const T soft = T(1) - inertia * c;
  const T den = kr + k * soft;
  return {(kr * b + k * inertia * alpha0) / den, (soft * b - inertia * alpha0) / den};
}

/// Joint accelerations of the state in `w` (muscle torques in w.tau), adding
/// the device's torques to w.tau; with a quasi-static strap `spring` and
/// `tilt` receive the back spring's torque τ [N·m] and the strap's tilt δθ
/// [rad] (else 0: the device outputs give the parts' torques).
template <typename T>
VecX<T> joint_accelerations(const LiftShared& s, LiftWork<T>& w, const T* p, const T* u, T& spring, T& tilt) {
  spring = tilt = T(0);
  if (!s.strap) {
    add_exo_torques(s.exo, p, u, w.q, w.qd, w.tau);
    return aba(w.model, w.data, w.q, w.qd, w.tau);
  }
  const ExoSpring& sp = s.exo.springs[0];
  const ExoCuff& c = s.exo.cuffs[0];
  const T b = spring_torque(sp, p, span_sum<T>(sp.dofs, w.q), span_sum<T>(sp.dofs, w.qd));
  const VecX<T> qdd0 = aba(w.model, w.data, w.q, w.qd, w.tau);
  VecX<T> unit = w.tau;
  for (int i : sp.dofs) unit[i] += T(1);
  const VecX<T> response = aba(w.model, w.data, w.q, w.qd, unit) - qdd0;  // M⁻¹ s: q̈ per N·m of spring torque
  T alpha0(0), gain(0);
  for (int i : s.trunk_chain) {
    alpha0 += qdd0[i];
    gain += response[i];
  }
  const double inertia = s.exo.segments[c.segment].inertia_com(1, 1);
  const auto st = strap_tilt(b, sp.stiffness.get(p), c.rotational_stiffness.get(p), inertia, alpha0, gain);
  spring = st[0];
  tilt = st[1];
  for (int i : sp.dofs) w.tau[i] += spring;
  return qdd0 + response * spring;
}

struct LiftOde {
  std::shared_ptr<LiftShared> s;
  int box = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* xdot) const {
    LiftWork<T>& w = s->work.template get<T>();
    if (!load_state(*s, w, box, x, u, p)) {
      for (int i = 0; i < 2 * kHuman; ++i) xdot[i] = T(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    T spring, tilt;
    const VecX<T> qdd = joint_accelerations(*s, w, p, u, spring, tilt);
    for (int i = 0; i < kHuman; ++i) {
      xdot[i] = x[kHuman + i];
      xdot[kHuman + i] = qdd[i];
    }
  }
};

/// The human's outputs; the device's follow (output_names).
const std::vector<std::string> kOutputs = {"lumbar_moment_Nm", "thoracic_moment_Nm", "lumbar_extension_moment_Nm",
                                           "grip_x_m", "grip_z_m"};
/// Per exo segment: its interaction force and moment on the human at its
/// attachment (world x, z [N], y [N·m]).
const char* const kSegmentParts[] = {"_fx_N", "_fz_N", "_my_Nm"};
/// Per cuff: its load on the human (world x, z [N], y [N·m] about the
/// attachment) and its deflection (slides along the trunk's x, z [m], tilt [rad]).
const char* const kCuffParts[] = {"_fx_N", "_fz_N", "_my_Nm", "_dx_m", "_dz_m", "_dtheta_rad"};

std::vector<std::string> output_names(const Exoskeleton& exo) {
  std::vector<std::string> out = kOutputs;
  for (const auto& name : device_output_names(exo)) out.push_back(name);
  for (const auto& seg : exo.segments)
    for (const char* part : kSegmentParts) out.push_back(seg.name + part);
  for (const auto& c : exo.cuffs)
    for (const char* part : kCuffParts) out.push_back(c.name + part);
  return out;
}

/// The quasi-static strap's load on the human and its deflection, from its
/// spring law: the slides from the frame's translational balance
/// k δ = m (g − a_A) in trunk axes (a_A: the attachment point's acceleration),
/// the tilt δθ from joint_accelerations; the human feels k δ at A and k_r δθ
/// about y. `data` holds the forward kinematics with q̈.
std::array<double, 6> strap_load(const LiftShared& s, const DataTpl<double>& data, const Model& model, const double* p,
                                 double tilt) {
  const ExoCuff& c = s.exo.cuffs[0];
  const ExoSegment& seg = s.exo.segments[c.segment];
  const double k = c.stiffness.get(p), kr = c.rotational_stiffness.get(p);
  const Eigen::Vector3d at(seg.attachment[0].value, seg.attachment[1].value, seg.attachment[2].value);
  const Mat3<double>& E = data.X_0[seg.body].E;  // world -> trunk axes
  const Eigen::Vector3d a = point_acceleration(data, seg.body, at);
  const Eigen::Vector3d slide = E * (seg.mass * (model.gravity - a)) / k;
  const Eigen::Vector3d F = E.transpose() * (k * Eigen::Vector3d(slide.x(), 0, slide.z()));
  const double M = (E.transpose() * Eigen::Vector3d(0, kr * tilt, 0)).y();
  return {F.x(), F.z(), M, slide.x(), slide.z(), tilt};
}

struct LiftOutputs {
  std::shared_ptr<LiftShared> s;
  int box = 0;
  int dim = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    if constexpr (!std::is_same_v<T, double>) {
      for (int i = 0; i < dim; ++i) out[i] = T(0);
    } else {
      LiftWork<double>& w = s->work.d;
      if (!load_state(*s, w, box, x, u, p)) {
        for (int i = 0; i < dim; ++i) out[i] = std::numeric_limits<double>::quiet_NaN();
        return;
      }
      const VecX<double> tau_human = w.tau;
      double spring = 0, tilt = 0;
      const VecX<double> qdd = joint_accelerations(*s, w, p, u, spring, tilt);
      out[0] = tau_human[s->body.lumbar];
      out[1] = tau_human[s->body.thoracic];
      out[2] = -tau_human[s->body.lumbar];
      // Interaction wrenches need the human alone (body-frame velocities and accelerations).
      forward_kinematics(w.model, w.data, w.q, w.qd, qdd);
      const Eigen::Vector3d g = point_position(w.data, s->body.hand_body, s->body.grip);
      out[3] = g.x();
      out[4] = g.z();
      double* o = out + kOutputs.size();
      device_outputs(s->exo, s->exo, p, u, w.q, w.qd, o);
      if (s->strap) o[0] = spring;  // the back spring in series with the strap's tilt
      o += device_output_names(s->exo).size();
      // Each segment's Newton–Euler load on the human plus the moments it passes on
      // (with a strap: the frame alone, plus the series spring torque).
      const Exoskeleton& ne = s->strap ? s->frame : s->exo;
      auto wr = interaction_wrenches(ne, w.model, w.data, p, u, w.q, w.qd);
      if (s->strap) {
        const int last = s->exo.springs[0].dofs.back();
        wr[0].template head<3>() += spring * (w.data.X_0[last].E.transpose() * w.model.axis[last]);
      }
      for (size_t k = 0; k < wr.size(); ++k) {
        const Vec6<double> at = wrench_about(wr[k], attachment_position(s->exo.segments[k], w.data, p));
        *o++ = at[3];
        *o++ = at[5];
        *o++ = at[1];
      }
      if (s->strap)
        for (double v : strap_load(*s, w.data, w.model, p, tilt)) *o++ = v;
    }
  }
};

/// Initial guess: a smooth joint-space path upright -> grasp pose (bend),
/// held (pause), back to upright (lift), with the activations that hold each
/// sampled pose statically (gravity compensation by RNEA, split into the
/// agonist of each pair; the exo spring at its initial design included, in
/// series with the strap's tilt for a compliant attachment).
void static_guess(LiftShared& s, const LiftingOptions& o, InitialGuess& guess) {
  const int per_stage = 8;
  double t0 = 0;
  LiftWork<double>& w = s.work.d;
  std::vector<double> p = guess.parameters;
  const double* pp = p.empty() ? nullptr : p.data();
  for (int k = 0; k < 3; ++k) {
    const int box = k == 2 ? 1 : 0;
    for (int j = k == 0 ? 0 : 1; j <= per_stage; ++j) {  // stage boundaries once
      const double r = static_cast<double>(j) / per_stage;
      // Fraction of the way from upright to the grasp pose (smoothstep: rest at both ends).
      const double f = k == 0 ? r * r * (3 - 2 * r) : k == 1 ? 1.0 : 1 - r * r * (3 - 2 * r);
      std::vector<double> x(2 * kHuman, 0.0), u(s.body.drives.size(), 0.0);
      for (int i = 0; i < kHuman; ++i) x[i] = f * o.grasp_pose[i];
      load_state(s, w, box, x.data(), u.data(), pp);  // muscle torques at zero activation
      VecX<double> tau_exo = VecX<double>::Zero(kHuman);
      for (const auto& sp : s.exo.springs) {
        double t = spring_torque(sp, pp, span_sum<double>(sp.dofs, w.q), 0.0);
        if (s.strap)
          t = strap_tilt(t, sp.stiffness.get(pp), s.exo.cuffs[0].rotational_stiffness.get(pp), 0.0, 0.0, 0.0)[0];
        for (int i : sp.dofs) tau_exo[i] += t;
      }
      const VecX<double> zero = VecX<double>::Zero(kHuman);
      const VecX<double> need = rnea(w.model, w.data, w.q, zero, zero) - tau_exo - w.tau;
      for (size_t m = 0; m < s.body.drives.size(); ++m) {
        const MuscleDrive& d = s.body.drives[m];
        const TorqueMuscle& mu = s.body.muscles.muscles[d.muscle];
        const double full = d.gain * (mu.joint_torque(x[d.dof], 0.0, 1.0) - mu.joint_torque(x[d.dof], 0.0, 0.0));
        const double a = need[d.dof] / full;
        u[m] = std::clamp(a, 0.0, 1.0);
      }
      guess.sample_time.push_back(t0 + r * o.durations[k]);
      guess.sample_states.push_back(x);
      guess.sample_controls.push_back(u);
    }
    t0 += o.durations[k];
  }
}

}  // namespace

const std::vector<std::string>& lifting_dofs() {
  static const std::vector<std::string> dofs = {"lumbar_flexion", "thoracic_flexion"};
  return dofs;
}

SagittalLifter make_sagittal_lifter(const Model& subject, const MuscleSet& set, double shoulder_flexion,
                                    double elbow_flexion) {
  ReduceOptions ro;
  ro.keep = lifting_dofs();
  for (const char* side : {"_l", "_r"}) {
    ro.remove_bodies.push_back(subject.body_name[subject.require_dof(std::string("hip_flexion") + side)]);
    ro.locked_values[std::string("shoulder_flexion") + side] = shoulder_flexion;
    ro.locked_values[std::string("elbow_flexion") + side] = elbow_flexion;
  }
  SagittalLifter out;
  out.reduced = reduce_model(subject, ro);
  const Model& m = out.reduced.model;
  out.lumbar = m.require_dof("lumbar_flexion");
  out.thoracic = m.require_dof("thoracic_flexion");
  out.trunk_body = out.thoracic;
  const int hand = subject.require_body("hand_r");
  out.hand_body = out.reduced.anchor[hand];
  out.grip = out.reduced.point_in_anchor(hand, subject.I[hand].com());
  out.muscles = without_passive_torques(set);  // why: predict/muscle_drive.hpp
  const std::vector<std::pair<std::string, double>> muscle_dofs = {{"lumbar_flexion", 1.0}, {"thoracic_flexion", 1.0}};
  const std::array<int, 2> dofs{out.lumbar, out.thoracic};
  for (int k = 0; k < 2; ++k)
    for (const char* role : {".extensor", ".flexor"}) {
      const std::string name = muscle_dofs[k].first + role;
      const int idx = set.index(name);
      if (idx < 0)
        throw ModelError("sagittal lifter: the muscle set has no muscle '" + name + "'; use a full-body set");
      out.drives.push_back(MuscleDrive{idx, dofs[k], muscle_dofs[k].second});
    }
  return out;
}

namespace {

/// The devices the lifter can model: any parts on its DoFs, with at most one
/// compliant cuff, which is quasi-static under the one spring that pushes on
/// its segment (see the file comment). Throws InputError otherwise.
void check_device(const Exoskeleton& exo, const Model& m) {
  exo.validate(m);
  if (exo.cuffs.empty()) return;
  const ExoCuff& c = exo.cuffs[0];
  if (exo.cuffs.size() > 1 || exo.springs.size() != 1 || !exo.actuators.empty() || c.dofs[0] >= 0 ||
      exo.springs[0].body != exo.segments[c.segment].body)
    throw InputError("lifting task: exoskeleton " + exo.name +
                     ": a compliant attachment is modelled as one quasi-static strap under one spring; use "
                     "attachment rigid for this device");
}

/// Bend, pause and lift: dynamics (the box in the hand during the lift),
/// effort, bounds, the grip on the handle, upright rest at both ends.
void add_stages(const std::shared_ptr<LiftShared>& shared, const LiftingOptions& o, LiftingTask& task) {
  Problem& pb = task.problem;
  // Bounds: angles [rad] and rates [rad/s].
  std::vector<double> xl(2 * kHuman), xu(2 * kHuman);
  for (int i = 0; i < kHuman; ++i) {
    xl[i] = -0.5;
    xu[i] = 1.5;
    xl[kHuman + i] = -8.0;
    xu[kHuman + i] = 8.0;
  }
  pb.state_scale = {1, 1, 3, 3};
  const int nu = pb.nu();
  std::vector<double> ul(nu, 0.0), uu(nu, 1.0);  // activations
  actuator_control_bounds(task.exo, ul, uu);
  const std::vector<std::string>& outputs = task.output_names;
  const char* names[3] = {"bend", "pause", "lift"};
  for (int k = 0; k < 3; ++k) {
    Stage st;
    st.name = names[k];
    st.intervals = o.intervals[k];
    st.duration = o.durations[k];
    const int box = k == 2 ? 1 : 0;
    st.dynamics = NodeFunction(2 * kHuman, LiftOde{shared, box});
    st.lagrange = NodeFunction(1, [](const auto&, const auto*, const auto* u, const auto*, auto* l) {
      l[0] = u[0] * u[0];
      for (int j = 1; j < 4; ++j) l[0] += u[j] * u[j];
    });
    const int dim = static_cast<int>(outputs.size());
    st.outputs = NodeFunction(dim, LiftOutputs{shared, box, dim});
    st.output_names = outputs;
    st.x_lower = xl;
    st.x_upper = xu;
    if (k == 1)  // pause: the hands hold the box, which rests on the floor, so the body is still
      for (int i = kHuman; i < 2 * kHuman; ++i) st.x_lower[i] = st.x_upper[i] = 0.0;
    st.u_lower = ul;
    st.u_upper = uu;
    if (k == 1)
      st.path.push_back(
          PathConstraint{"grip on handle", NodeFunction(2, GripOnHandle<LiftShared>{shared}), {0, 0}, {0, 0}});
    pb.stages.push_back(st);
  }
  pb.point_constraints.push_back(PointConstraint{
      "grip on handle at the end of bend", 0, -1, NodeFunction(2, GripOnHandle<LiftShared>{shared}), {0, 0}, {0, 0}});
  // Upright rest at both ends (the lift's end with the box).
  const std::vector<double> rest(2 * kHuman, 0.0);
  pb.bound_state(0, 0, rest, rest);
  pb.bound_state(2, -1, rest, rest);
}

}  // namespace

LiftingTask lifting_task(const SagittalLifter& body, const LiftingOptions& o, const Exoskeleton& exo) {
  if (const std::string bad = o.validate(); !bad.empty()) throw InputError("lifting task: " + bad);
  LiftingTask task;
  Problem& pb = task.problem;
  task.model = body.reduced.model;
  Model& m = task.model;
  for (const auto& d : body.drives) pb.control_names.push_back(body.muscles.muscles[d.muscle].params().name);

  const bool compliant = !exo.cuffs.empty();
  task.exo = exo;
  if (!exo.empty()) {
    check_device(exo, m);
    task.exo.add_to_problem(pb);
  }
  for (int i = 0; i < kHuman; ++i) pb.state_names.push_back(m.dof_name[i]);
  for (int i = 0; i < kHuman; ++i) pb.state_names.push_back(m.dof_name[i] + "_dot");

  auto shared = std::make_shared<LiftShared>(
      LiftShared{body,
                 task.exo,
                 Eigen::Vector3d::Zero(),
                 PerScalar<LiftWork>{LiftWork<double>(m, {}), LiftWork<Jet>(m.cast<Jet>(), {})},
                 compliant,
                 task.exo,
                 {}});
  if (compliant) {
    shared->frame.springs.clear();
    shared->frame.cuffs.clear();
    for (int b = body.trunk_body; b >= 0; b = m.parent[b]) shared->trunk_chain.push_back(b);  // body i = DoF i
  }
  std::array<std::vector<SpatialInertia<double>>, 2> base{m.I, m.I};
  const double s = o.box_size;
  base[1][body.hand_body] +=
      SpatialInertia<double>::from_com(o.box_mass, body.grip, Eigen::Matrix3d::Identity() * o.box_mass * s * s / 6.0);
  shared->work.d.base = base;
  shared->work.j.base = cast_bases<Jet>(base);
  {
    LiftWork<double>& w = shared->work.d;
    for (int i = 0; i < kHuman; ++i) w.q[i] = o.grasp_pose[i];
    forward_kinematics(w.model, w.data, w.q);
    shared->handle = point_position(w.data, body.hand_body, body.grip);
  }

  task.output_names = output_names(task.exo);
  add_stages(shared, o, task);

  for (const auto& [name, v] : task.exo.design_values())
    if (v->optimise) task.guess.parameters.push_back(v->value);
  // Strength scales a caller made parameters (predict/lifting_tracking.hpp): the guess evaluates them too.
  for (const auto& d : body.drives)
    if (d.strength.index >= 0) {
      task.guess.parameters.resize(std::max<size_t>(task.guess.parameters.size(), d.strength.index + 1), 1.0);
      task.guess.parameters[d.strength.index] = d.strength.value;
    }
  static_guess(*shared, o, task.guess);
  return task;
}

LiftingReport lifting_report(const LiftingTask& task, const Solution& sol) {
  LiftingReport r;
  r.objective = sol.objective;
  auto col = [&](const std::string& name) {
    return static_cast<int>(std::find(task.output_names.begin(), task.output_names.end(), name) -
                            task.output_names.begin());
  };
  const int thor = col("thoracic_moment_Nm"), ext = col("lumbar_extension_moment_Nm");
  r.device_peaks = device_peaks(task.exo, task.output_names, sol);
  for (const auto& [name, peak] : r.device_peaks)
    if (name.size() > 10 && name.compare(name.size() - 10, 10, "_torque_Nm") == 0)
      r.peak_exo_torque = std::max(r.peak_exo_torque, peak);
  for (const auto& st : sol.stages) {
    for (size_t k = 0; k < st.outputs.size(); ++k) {
      const auto& o = st.outputs[k];
      r.peak_lumbar_extension = std::max(r.peak_lumbar_extension, o[ext]);
      r.peak_thoracic_extension = std::max(r.peak_thoracic_extension, -o[thor]);
      for (const auto& seg : task.exo.segments) {
        const int fx = col(seg.name + "_fx_N"), fz = col(seg.name + "_fz_N"), my = col(seg.name + "_my_Nm");
        r.peak_interaction_force = std::max(r.peak_interaction_force, std::hypot(o[fx], o[fz]));
        r.peak_interaction_moment = std::max(r.peak_interaction_moment, std::abs(o[my]));
      }
      for (const auto& c : task.exo.cuffs) {
        const int cx = col(c.name + "_fx_N"), cz = col(c.name + "_fz_N"), cm = col(c.name + "_my_Nm");
        r.peak_strap_force = std::max(r.peak_strap_force, std::hypot(o[cx], o[cz]));
        r.peak_strap_moment = std::max(r.peak_strap_moment, std::abs(o[cm]));
      }
      if (k > 0) {
        const double dt = st.time[k] - st.time[k - 1];
        r.cumulative_lumbar_extension += 0.5 * dt * (std::max(0.0, o[ext]) + std::max(0.0, st.outputs[k - 1][ext]));
      }
    }
  }
  return r;
}

}  // namespace bodytwin::predict
