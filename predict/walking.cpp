#include "predict/walking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "core/error.hpp"
#include "devices/device_outputs.hpp"
#include "model/activation_dynamics.hpp"
#include "model/constrained_dynamics.hpp"
#include "model/impact.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::predict {

using namespace devices;
using namespace ocp;

namespace {

constexpr int kDofs = 9;
constexpr int kSingle = 0, kDouble = 1;  // constraint sets (and stages)
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Stance foot contact rows: heel x, heel z, toe z (world axes) per foot in the set.
template <typename T>
std::vector<ConstraintTpl<T>> contact_set(const SagittalWalker& b, const std::vector<std::pair<int, double>>& feet) {
  std::vector<ConstraintTpl<T>> set;
  for (const auto& [side, heel_x] : feet) {
    const std::string s = side == 0 ? "left" : "right";
    set.push_back(point_constraint<T>(s + " heel", b.foot_body[side], Vec3<T>(b.heel[side].template cast<T>()),
                                      Vec3<T>(T(heel_x), T(0), T(0)), {Vec3<T>::UnitX(), Vec3<T>::UnitZ()}));
    set.push_back(point_constraint<T>(s + " toe", b.foot_body[side], Vec3<T>(b.toe[side].template cast<T>()),
                                      Vec3<T>(T(heel_x), T(0), T(0)), {Vec3<T>::UnitZ()}));
  }
  return set;
}

template <typename T>
struct WalkWork {
  WalkWork(const ModelTpl<T>& m, std::array<std::vector<ConstraintTpl<T>>, 2> s)
      : model(m), data(model), sets(std::move(s)), q(m.nv()), qd(m.nv()), tau(m.nv()), qd_plus(m.nv()) {
    // Reserved: a reallocation would copy the Eigen factorisations, whose
    // `m_info` is uninitialised until the first compute() (UBSan: invalid enum load).
    cd.reserve(sets.size());
    for (const auto& set : sets) cd.emplace_back(model, set);
  }
  ModelTpl<T> model;
  DataTpl<T> data;
  std::array<std::vector<ConstraintTpl<T>>, 2> sets;  ///< single (right foot), double (both feet) support
  std::vector<ConstraintDataTpl<T>> cd;
  VecX<T> q, qd, tau, qd_plus;
  std::vector<SpatialInertia<T>> base;  ///< human inertias (exo segments added per call)
};

struct WalkShared {
  SagittalWalker body;
  /// The device as engaged in each stage (single, double support:
  /// Exoskeleton::engaged with the feet on the ground), and all its parts.
  std::array<Exoskeleton, 2> exo;
  Exoskeleton all;
  std::vector<int> act;  ///< per drive: activation state index or −1
  double friction = 0.8;
  double step = 0;  ///< [m]
  ConstrainedDynamicsOptions cdo;
  PerScalar<WalkWork> work;
};

/// Loads q, q̇ and the muscle (+ exo) generalized forces. False for a
/// non-finite state or control (the muscle curves must not see NaN).
template <typename T>
bool load_state(WalkShared& s, WalkWork<T>& w, int set, const T* x, const T* u, const T* p, bool with_exo = true) {
  const int nx = 2 * kDofs + static_cast<int>(std::count_if(s.act.begin(), s.act.end(), [](int i) { return i >= 0; }));
  for (int i = 0; i < nx; ++i)
    if (!std::isfinite(scalar_value(x[i]))) return false;
  for (size_t m = 0; m < s.body.drives.size(); ++m)
    if (!std::isfinite(scalar_value(u[m]))) return false;
  apply_segment_inertias(s.exo[set], w.base, p, w.model);
  for (int i = 0; i < kDofs; ++i) {
    w.q[i] = x[i];
    w.qd[i] = x[kDofs + i];
    w.tau[i] = T(0);
  }
  add_drive_torques(
      s.body.drives, s.body.muscles, p, [&](size_t m) { return s.act[m] >= 0 ? x[s.act[m]] : u[m]; }, w.q, w.qd, w.tau);
  if (with_exo) add_exo_torques(s.exo[set], p, u, w.q, w.qd, w.tau);
  return true;
}

struct WalkOde {
  std::shared_ptr<WalkShared> s;
  int set = kSingle;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* xdot) const {
    WalkWork<T>& w = s->work.template get<T>();
    const int nx = 2 * kDofs + static_cast<int>(s->body.drives.size());  // upper bound for the NaN fill
    if (!load_state(*s, w, set, x, u, p)) {
      for (int i = 0; i < nx; ++i) xdot[i] = T(kNaN);
      return;
    }
    constrained_forward_dynamics(w.model, w.data, w.cd[set], w.sets[set], w.q, w.qd, w.tau, s->cdo);
    for (int i = 0; i < kDofs; ++i) {
      xdot[i] = x[kDofs + i];
      xdot[kDofs + i] = w.data.qdd[i];
    }
    for (size_t m = 0; m < s->act.size(); ++m)
      if (s->act[m] >= 0) xdot[s->act[m]] = activation_rate_smooth(u[m], x[s->act[m]], s->body.muscles.activation);
  }
};

/// Per stance foot: heel Fz, toe Fz, μFn − Fx, μFn + Fx (all ≥ 0) [N].
struct ContactForces {
  std::shared_ptr<WalkShared> s;
  int set = kSingle;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    WalkWork<T>& w = s->work.template get<T>();
    const int feet = set == kSingle ? 1 : 2;
    if (!load_state(*s, w, set, x, u, p)) {
      for (int i = 0; i < 4 * feet; ++i) out[i] = T(kNaN);
      return;
    }
    constrained_forward_dynamics(w.model, w.data, w.cd[set], w.sets[set], w.q, w.qd, w.tau, s->cdo);
    const VecX<T>& l = w.cd[set].lambda;
    for (int f = 0; f < feet; ++f) {
      const T fn = l[3 * f + 1] + l[3 * f + 2];
      out[4 * f] = l[3 * f + 1];
      out[4 * f + 1] = l[3 * f + 2];
      out[4 * f + 2] = T(s->friction) * fn - l[3 * f];
      out[4 * f + 3] = T(s->friction) * fn + l[3 * f];
    }
  }
};

/// Left foot: heel z, toe z [m] (swing clearance, ≥ 0), or with `landing`
/// heel x − d, heel z, toe z (= 0 at heel strike).
struct LeftFoot {
  std::shared_ptr<WalkShared> s;
  bool landing = false;
  template <typename T>
  void operator()(const T&, const T* x, const T*, const T*, T* out) const {
    WalkWork<T>& w = s->work.template get<T>();
    for (int i = 0; i < kDofs; ++i) w.q[i] = x[i];
    forward_kinematics(w.model, w.data, w.q);
    const Vec3<T> heel = point_position(w.data, s->body.foot_body[0], Vec3<T>(s->body.heel[0].cast<T>()));
    const Vec3<T> toe = point_position(w.data, s->body.foot_body[0], Vec3<T>(s->body.toe[0].cast<T>()));
    int k = 0;
    if (landing) out[k++] = heel.x() - s->step;
    out[k++] = heel.z();
    out[k] = toe.z();
  }
};

/// Left heel strike: plastic impact of the double-support set; q and the
/// activations are unchanged.
struct HeelStrike {
  std::shared_ptr<WalkShared> s;
  int nx = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T*, const T* p, T* out) const {
    WalkWork<T>& w = s->work.template get<T>();
    for (int i = 0; i < nx; ++i) out[i] = x[i];
    for (int i = 0; i < nx; ++i)
      if (!std::isfinite(scalar_value(x[i]))) {
        for (int j = 0; j < nx; ++j) out[j] = T(kNaN);
        return;
      }
    apply_segment_inertias(s->exo[kSingle], w.base, p, w.model);
    for (int i = 0; i < kDofs; ++i) {
      w.q[i] = x[i];
      w.qd[i] = x[kDofs + i];
    }
    impact(w.model, w.data, w.cd[kDouble], w.sets[kDouble], w.q, w.qd, w.qd_plus);
    for (int i = 0; i < kDofs; ++i) out[kDofs + i] = w.qd_plus[i];
  }
};

/// x_a (start of single support) − mirror(x_b) (end of double support) with
/// the root moved back by the step length.
struct MirrorLink {
  std::vector<int> mirror;  ///< state index of the other side's counterpart
  int root_x = 0;
  double step = 0;
  template <typename T>
  void operator()(const T* xa, const T* xb, const T*, T* out) const {
    for (size_t i = 0; i < mirror.size(); ++i) out[i] = xa[i] - xb[mirror[i]];
    out[root_x] += T(step);
  }
};

/// The human's outputs, then the device's (devices/device_outputs.hpp).
std::vector<std::string> output_names(const Exoskeleton& exo) {
  std::vector<std::string> n;
  for (const char* sd : {"l", "r"})
    for (const char* c : {"heel_fx_", "heel_fz_", "toe_fz_"}) n.push_back(std::string(c) + sd + "_N");
  for (const char* sd : {"l", "r"}) {
    const std::string x = sd;
    n.push_back("ankle_moment_" + x + "_Nm");
    n.push_back("ankle_extensor_torque_" + x + "_Nm");
    n.push_back("ankle_flexor_torque_" + x + "_Nm");
  }
  for (const char* sd : {"l", "r"})
    for (const char* c : {"heel_z_", "toe_z_"}) n.push_back(std::string(c) + sd + "_m");
  for (const auto& name : device_output_names(exo)) n.push_back(name);
  return n;
}

struct WalkOutputs {
  std::shared_ptr<WalkShared> s;
  int set = kSingle;
  int dim = 0;
  template <typename T>
  void operator()(const T&, const T* x, const T* u, const T* p, T* out) const {
    if constexpr (!std::is_same_v<T, double>) {
      for (int i = 0; i < dim; ++i) out[i] = T(0);
    } else {
      WalkWork<double>& w = s->work.d;
      if (!load_state(*s, w, set, x, u, p, false)) {
        for (int i = 0; i < dim; ++i) out[i] = kNaN;
        return;
      }
      const VecX<double> human = w.tau;
      add_exo_torques(s->exo[set], p, u, w.q, w.qd, w.tau);
      constrained_forward_dynamics(w.model, w.data, w.cd[set], w.sets[set], w.q, w.qd, w.tau, s->cdo);
      const VecX<double>& l = w.cd[set].lambda;
      for (int i = 0; i < 6; ++i) out[i] = 0;
      // Rows: single support = right foot; double support = right then left.
      for (int i = 0; i < 3; ++i) out[3 + i] = l[i];
      if (set == kDouble)
        for (int i = 0; i < 3; ++i) out[i] = l[3 + i];
      const SagittalWalker& b = s->body;
      for (int side = 0; side < 2; ++side) {
        double* o = out + 6 + 3 * side;
        o[0] = human[b.ankle[side]];
        o[1] = o[2] = 0;
        for (size_t m = 0; m < b.drives.size(); ++m) {
          if (b.drives[m].dof != b.ankle[side]) continue;
          const double a = s->act[m] >= 0 ? x[s->act[m]] : u[m];
          const bool extensor = b.muscles.muscles[b.drives[m].muscle].params().torque_sign < 0;
          o[extensor ? 1 : 2] += drive_torque(b.drives[m], b.muscles, p, w.q[b.ankle[side]], w.qd[b.ankle[side]], a);
        }
      }
      device_outputs(s->all, s->exo[set], p, u, w.q, w.qd, out + 16);
      forward_kinematics(w.model, w.data, w.q);
      for (int side = 0; side < 2; ++side) {
        out[12 + 2 * side] = point_position(w.data, b.foot_body[side], b.heel[side]).z();
        out[13 + 2 * side] = point_position(w.data, b.foot_body[side], b.toe[side]).z();
      }
    }
  }
};

/// Joint angles (hip, knee, ankle) of one leg placing its heel contact point
/// at (hx, hz) and its toe contact point at height tz, by Newton's method
/// with a finite-difference Jacobian from the current q (pelvis pose given).
void leg_ik(WalkWork<double>& w, const SagittalWalker& b, int side, double hx, double hz, double tz) {
  const std::array<int, 3> dofs{b.hip[side], b.knee[side], b.ankle[side]};
  auto residual = [&]() {
    forward_kinematics(w.model, w.data, w.q);
    const Eigen::Vector3d h = point_position(w.data, b.foot_body[side], b.heel[side]);
    const Eigen::Vector3d t = point_position(w.data, b.foot_body[side], b.toe[side]);
    return Eigen::Vector3d(h.x() - hx, h.z() - hz, t.z() - tz);
  };
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector3d r = residual();
    if (r.norm() < 1e-10) break;
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      w.q[dofs[j]] += 1e-7;
      J.col(j) = (residual() - r) / 1e-7;
      w.q[dofs[j]] -= 1e-7;
    }
    const Eigen::Vector3d step = J.colPivHouseholderQr().solve(-r);
    const double scale = std::min(1.0, 0.3 / std::max(1e-12, step.cwiseAbs().maxCoeff()));  // damped: ≤ 0.3 rad
    for (int j = 0; j < 3; ++j) w.q[dofs[j]] += scale * step[j];
    if (w.q[b.knee[side]] < 0.05) w.q[b.knee[side]] = 0.05;  // keep the knee-forward branch
  }
}

/// Initial guess: the pelvis moves at the average speed, as high as both legs
/// reach (97 % of the straight hip–ankle length), pitch 0; the stance feet
/// flat on their contact positions, the swing foot flat on a path from d
/// behind to d ahead lifted by swing_height·sin(πs); legs by inverse
/// kinematics; velocities by central differences; controls 0.05.
void walking_guess(WalkShared& s, const WalkingOptions& o, int nx, InitialGuess& guess) {
  WalkWork<double>& w = s.work.d;
  const SagittalWalker& b = s.body;
  w.model.I = w.base;
  w.q.setZero();
  forward_kinematics(w.model, w.data, w.q);
  const int hip_body = b.hip[1];
  const Eigen::Vector3d hip0 = point_position(w.data, hip_body, Eigen::Vector3d(Eigen::Vector3d::Zero()));
  const Eigen::Vector3d ankle0 = point_position(w.data, b.foot_body[1], Eigen::Vector3d(Eigen::Vector3d::Zero()));
  const Eigen::Vector3d heel0 = point_position(w.data, b.foot_body[1], b.heel[1]);
  const double reach = 0.97 * std::hypot(ankle0.x() - hip0.x(), ankle0.z() - hip0.z());
  const double ankle_dx = ankle0.x() - heel0.x(), ankle_dz = ankle0.z() - heel0.z();
  const double T0 = o.durations[0], T = o.durations[0] + o.durations[1], d = s.step;
  // Hip joint centre (world, pitch 0) = hip0 + (root_x, root_z).
  const double hip_x0 = ankle_dx - 0.5 * o.speed * T0;  // right heel at 0; mid-stance hip over the ankle
  auto pose = [&](double t, VecX<double>& q) {
    // Heels: right at 0; left from −d to d in single support, at d in double support.
    double lx = d, lz = 0;
    if (t < T0) {
      const double r = t / T0;
      lx = -d + 2 * d * r * r * (3 - 2 * r);
      lz = o.swing_height * std::sin(M_PI * r);
    }
    const double hx = hip_x0 + o.speed * t;
    double hz = kInf;
    for (const auto& [fx, fz] : {std::pair<double, double>{0.0, 0.0}, {lx, lz}}) {
      const double dx = fx + ankle_dx - hx;
      hz = std::min(hz, fz + ankle_dz + std::sqrt(std::max(0.0, reach * reach - dx * dx)));
    }
    w.q = q;
    w.q[b.root_x] = hx - hip0.x();
    w.q[b.root_z] = hz - hip0.z();
    w.q[b.root_pitch] = 0;
    leg_ik(w, b, 1, 0.0, 0.0, 0.0);
    leg_ik(w, b, 0, lx, lz, lz);
    q = w.q;
  };
  const int samples = 2 * (o.intervals[0] + o.intervals[1]) + 2;
  VecX<double> q = VecX<double>::Zero(kDofs), qa = q, qb = q;
  for (int side = 0; side < 2; ++side) q[b.knee[side]] = 0.3;
  for (int j = 0; j <= samples; ++j) {
    const double t = T * j / samples, h = 1e-4;
    pose(t, q);
    qa = q;
    qb = q;
    pose(t - h, qa);
    pose(t + h, qb);
    std::vector<double> x(nx, 0.0);
    for (int i = 0; i < kDofs; ++i) {
      x[i] = q[i];
      x[kDofs + i] = (qb[i] - qa[i]) / (2 * h);
    }
    for (int i = 2 * kDofs; i < nx; ++i) x[i] = 0.05;
    guess.sample_time.push_back(t);
    guess.sample_states.push_back(x);
    guess.sample_controls.push_back(std::vector<double>(b.drives.size(), 0.05));
  }
}

}  // namespace

const std::vector<std::string>& walking_dofs() {
  static const std::vector<std::string> dofs = [] {
    std::vector<std::string> d = {"root_tx", "root_tz", "root_tilt"};
    for (const char* j : {"hip_flexion", "knee_flexion", "ankle_flexion"})
      for (const char* side : {"_l", "_r"}) d.push_back(std::string(j) + side);
    return d;
  }();
  return dofs;
}

SagittalWalker make_sagittal_walker(const Model& subject, const MuscleSet& set) {
  ReduceOptions ro;
  ro.keep = walking_dofs();
  SagittalWalker out;
  out.reduced = reduce_model(subject, ro);
  const Model& m = out.reduced.model;
  out.root_x = m.require_dof("root_tx");
  out.root_z = m.require_dof("root_tz");
  out.root_pitch = m.require_dof("root_tilt");
  const char* sides[2] = {"_l", "_r"};
  const char* prefix[2] = {"L", "R"};
  for (int s = 0; s < 2; ++s) {
    out.hip[s] = m.require_dof(std::string("hip_flexion") + sides[s]);
    out.knee[s] = m.require_dof(std::string("knee_flexion") + sides[s]);
    out.ankle[s] = m.require_dof(std::string("ankle_flexion") + sides[s]);
    out.shank_body[s] = out.knee[s];
    out.foot_body[s] = out.ankle[s];
    for (const char* pt : {"HEEL_CONTACT", "TOE_CONTACT"}) {
      const std::string name = prefix[s] + std::string(pt);
      const int k = subject.marker_index(name);
      if (k < 0)
        throw ModelError("sagittal walker: the model has no contact marker '" + name +
                         "'; use a 39-DoF template model");
      const auto& mk = subject.markers[k];
      if (out.reduced.anchor[mk.body] != out.foot_body[s])
        throw ModelError("sagittal walker: marker '" + name + "' is not on the foot moved by ankle_flexion" + sides[s]);
      (pt[0] == 'H' ? out.heel : out.toe)[s] = out.reduced.point_in_anchor(mk.body, mk.position);
    }
  }
  out.muscles = without_passive_torques(set);  // why: predict/muscle_drive.hpp
  for (int s = 0; s < 2; ++s)
    for (const char* j : {"hip_flexion", "knee_flexion", "ankle_flexion"})
      for (const char* role : {".extensor", ".flexor"}) {
        const std::string name = std::string(j) + sides[s] + role;
        const int idx = set.index(name);
        if (idx < 0)
          throw ModelError("sagittal walker: the muscle set has no muscle '" + name + "'; use a full-body set");
        out.drives.push_back(MuscleDrive{idx, m.require_dof(std::string(j) + sides[s]), 1.0});
      }
  return out;
}

namespace {

/// States (q, q̇, activations under activation dynamics) and controls
/// (excitations or activations) of the task; fills task.activation_state.
void name_states_and_controls(const SagittalWalker& body, const WalkingOptions& o, WalkingTask& task) {
  Problem& pb = task.problem;
  const Model& m = body.reduced.model;
  for (int i = 0; i < kDofs; ++i) pb.state_names.push_back(m.dof_name[i]);
  for (int i = 0; i < kDofs; ++i) pb.state_names.push_back(m.dof_name[i] + "_dot");
  for (const auto& d : body.drives) {
    const std::string& name = body.muscles.muscles[d.muscle].params().name;
    const bool dynamic = o.all_activation_dynamics || d.dof == body.ankle[0] || d.dof == body.ankle[1];
    task.activation_state.push_back(dynamic ? pb.nx() : -1);
    if (dynamic) pb.state_names.push_back(name + ".activation");
    pb.control_names.push_back(name + (dynamic ? ".excitation" : ".activation"));
  }
}

/// State bounds [rad, m, rad/s, m/s; activations in [0, 1]] of both stages.
void state_bounds(const SagittalWalker& body, int nx, std::vector<double>& xl, std::vector<double>& xu) {
  xl.assign(nx, 0.0);
  xu.assign(nx, 1.0);
  const double big = 1e3;
  for (int i = 0; i < kDofs; ++i) {
    xl[i] = -3.0;
    xu[i] = 3.0;
    xl[kDofs + i] = -20.0;
    xu[kDofs + i] = 20.0;
  }
  xl[body.root_x] = -big;
  xu[body.root_x] = big;
  xl[body.root_z] = -2.0;  // root_tz moves the pelvis from its position at q = 0
  xu[body.root_z] = 2.0;
  // Trunk and pelvis nearly upright (the spine is locked to the pelvis): without
  // this bound the coarse-grid optimum was a crouched gait leaning 0.35 rad forward.
  xl[body.root_pitch] = -0.15;
  xu[body.root_pitch] = 0.15;
  for (int s = 0; s < 2; ++s) {
    xl[body.knee[s]] = 0.0;  // no hyperextension
    xu[body.knee[s]] = 2.0;
    xl[body.hip[s]] = -1.0;
    xu[body.hip[s]] = 1.5;
    xl[body.ankle[s]] = -0.8;
    xu[body.ankle[s]] = 0.6;
  }
}

/// Single and double support: dynamics, effort, contact and swing-foot
/// constraints, outputs; the heel strike between them.
void add_stages(const std::shared_ptr<WalkShared>& shared, const WalkingOptions& o, int nx, WalkingTask& task) {
  Problem& pb = task.problem;
  std::vector<double> xl, xu;
  state_bounds(shared->body, nx, xl, xu);
  const int nu = pb.nu();
  const char* names[2] = {"single support", "double support"};
  task.output_names = output_names(task.exo);
  for (int k = 0; k < 2; ++k) {
    Stage st;
    st.name = names[k];
    st.intervals = o.intervals[k];
    st.duration = o.durations[k];
    st.dynamics = NodeFunction(nx, WalkOde{shared, k});
    st.lagrange = NodeFunction(1, [nu](const auto&, const auto*, const auto* u, const auto*, auto* l) {
      l[0] = u[0] * u[0];
      for (int j = 1; j < nu; ++j) l[0] += u[j] * u[j];
    });
    const int nc = k == kSingle ? 4 : 8;
    st.path.push_back(PathConstraint{"contact forces", NodeFunction(nc, ContactForces{shared, k}),
                                     std::vector<double>(nc, 0.0), std::vector<double>(nc, kInf),
                                     std::vector<double>(nc, 500.0)});
    if (k == kSingle)
      st.path.push_back(PathConstraint{
          "swing foot above ground", NodeFunction(2, LeftFoot{shared, false}), {0, 0}, {kInf, kInf}, {0.05, 0.05}});
    st.outputs = NodeFunction(static_cast<int>(task.output_names.size()),
                              WalkOutputs{shared, k, static_cast<int>(task.output_names.size())});
    st.output_names = task.output_names;
    st.x_lower = xl;
    st.x_upper = xu;
    st.u_lower.assign(nu, 0.0);
    st.u_upper.assign(nu, 1.0);
    pb.stages.push_back(st);
  }
  pb.stages[kSingle].transition = NodeFunction(nx, HeelStrike{shared, nx});
  pb.point_constraints.push_back(PointConstraint{"left foot flat at the step length at heel strike",
                                                 0,
                                                 -1,
                                                 NodeFunction(3, LeftFoot{shared, true}),
                                                 {0, 0, 0},
                                                 {0, 0, 0},
                                                 {0.05, 0.05, 0.05}});
}

/// Periodicity: the start of single support is the left/right mirror of the
/// end of double support, one step length back (hip/knee/ankle and the
/// activations swap sides).
void add_periodicity(const SagittalWalker& body, int nx, WalkingTask& task) {
  Problem& pb = task.problem;
  // Mirror map: hip/knee/ankle and activations swap sides.
  std::vector<int> mirror(nx);
  for (int i = 0; i < nx; ++i) mirror[i] = i;
  for (int s = 0; s < 2; ++s)
    for (int dof : {body.hip[s], body.knee[s], body.ankle[s]}) {
      const int other = dof == body.hip[s]    ? body.hip[1 - s]
                        : dof == body.knee[s] ? body.knee[1 - s]
                                              : body.ankle[1 - s];
      mirror[dof] = other;
      mirror[kDofs + dof] = kDofs + other;
    }
  const int half = static_cast<int>(body.drives.size()) / 2;  // drives: left then right, same order
  for (int j = 0; j < half; ++j) {
    const int a = task.activation_state[j], b = task.activation_state[j + half];
    if (a >= 0 && b >= 0) {
      mirror[a] = b;
      mirror[b] = a;
    }
  }
  pb.link_constraints.push_back(LinkConstraint{"periodic step (left/right mirror)", 0, 0, 1, -1,
                                               LinkFunction(nx, MirrorLink{mirror, body.root_x, task.step_length}),
                                               std::vector<double>(nx, 0.0), std::vector<double>(nx, 0.0)});
}

}  // namespace

WalkingTask walking_task(const SagittalWalker& body, const WalkingOptions& o, const Exoskeleton& exo) {
  for (int k = 0; k < 2; ++k)
    if (o.intervals[k] < 1 || !(o.durations[k] > 0))
      throw InputError("walking task: stage " + std::to_string(k) + " needs intervals >= 1 and a duration > 0");
  if (!(o.speed > 0) || o.speed > 5) throw InputError("walking task: speed must be in (0, 5] m/s");
  if (!(o.friction >= 0)) throw InputError("walking task: friction coefficient must be >= 0");
  WalkingTask task;
  Problem& pb = task.problem;
  const Model& m = body.reduced.model;
  name_states_and_controls(body, o, task);
  const int nx = pb.nx();
  task.step_length = o.speed * (o.durations[0] + o.durations[1]);

  task.exo = exo;
  if (!exo.empty()) {
    exo.validate(m);
    if (!exo.cuffs.empty() || !exo.actuators.empty())
      throw InputError("walking task: exoskeleton " + exo.name +
                       ": compliant cuffs and motors are not modelled in walking; use springs with rigid attachments");
    task.exo.add_to_problem(pb);
  }

  const std::array<std::vector<ConstraintTpl<double>>, 2> sets{
      contact_set<double>(body, {{1, 0.0}}), contact_set<double>(body, {{1, 0.0}, {0, task.step_length}})};
  const std::array<std::vector<ConstraintTpl<Jet>>, 2> jsets{contact_set<Jet>(body, {{1, 0.0}}),
                                                             contact_set<Jet>(body, {{1, 0.0}, {0, task.step_length}})};
  // Single support: the right foot on the ground; double support: both.
  const std::array<Exoskeleton, 2> engaged{task.exo.engaged({body.foot_body[1]}),
                                           task.exo.engaged({body.foot_body[0], body.foot_body[1]})};
  auto shared = std::make_shared<WalkShared>(
      WalkShared{body,
                 engaged,
                 task.exo,
                 task.activation_state,
                 o.friction,
                 task.step_length,
                 {},
                 PerScalar<WalkWork>{WalkWork<double>(m, sets), WalkWork<Jet>(m.cast<Jet>(), jsets)}});
  // Baumgarte ω = 20/s (critically damped): K_v = 2ω, K_p = ω².
  shared->cdo.baumgarte_velocity_gain = 40.0;
  shared->cdo.baumgarte_position_gain = 400.0;
  shared->work.d.base = m.I;
  for (const auto& I : m.I) shared->work.j.base.push_back(I.template cast<Jet>());

  add_stages(shared, o, nx, task);
  add_periodicity(body, nx, task);
  pb.state_scale.assign(nx, 1.0);
  for (int i = kDofs; i < 2 * kDofs; ++i) pb.state_scale[i] = 3.0;

  for (const auto& [name, v] : task.exo.design_values())
    if (v->optimise && v->index >= static_cast<int>(task.guess.parameters.size()))
      task.guess.parameters.push_back(v->value);
  walking_guess(*shared, o, nx, task.guess);
  return task;
}

WalkingReport walking_report(const WalkingTask& task, const Solution& sol) {
  WalkingReport r;
  r.objective = sol.objective;
  r.step_length = task.step_length;
  auto col = [&](const std::string& name) {
    return static_cast<int>(std::find(task.output_names.begin(), task.output_names.end(), name) -
                            task.output_names.begin());
  };
  r.min_normal_force = kInf;
  for (size_t s = 0; s < sol.stages.size(); ++s)
    for (const auto& o : sol.stages[s].outputs) {
      for (const char* sd : {"l", "r"}) {
        const std::string x = sd;
        r.peak_ankle_plantarflexion = std::max(r.peak_ankle_plantarflexion, -o[col("ankle_moment_" + x + "_Nm")]);
        if (x == "r" || s == kDouble)
          r.min_normal_force =
              std::min({r.min_normal_force, o[col("heel_fz_" + x + "_N")], o[col("toe_fz_" + x + "_N")]});
      }
    }
  r.device_peaks = device_peaks(task.exo, task.output_names, sol);
  for (const auto& [name, peak] : r.device_peaks) r.peak_spring_torque = std::max(r.peak_spring_torque, peak);
  if (!task.exo.springs.empty()) {
    const ExoSpring& sp = task.exo.springs[0];
    const double* p = sol.parameters.empty() ? nullptr : sol.parameters.data();
    r.stiffness = sp.stiffness.get(p);
    r.rest_angle = sp.rest_angle.get(p);
  }
  return r;
}

Solution with_parameters(const Solution& sol, const std::vector<double>& parameters) {
  // Layout (ocp/transcription.hpp): states, controls, parameters, free
  // durations; the walking task has no free durations, so the parameters go last.
  Solution out = sol;
  out.parameters = parameters;
  out.z.insert(out.z.end(), parameters.begin(), parameters.end());
  if (!out.z_lower_multipliers.empty()) out.z_lower_multipliers.resize(out.z.size(), 0.0);
  if (!out.z_upper_multipliers.empty()) out.z_upper_multipliers.resize(out.z.size(), 0.0);
  return out;
}

}  // namespace bodytwin::predict
