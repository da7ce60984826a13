#include "ocp/examples.hpp"

#include <cmath>

#include "core/error.hpp"
#include "model/deleva1996.hpp"
#include "model/rnea.hpp"
#include "ocp/model_dynamics.hpp"

namespace bodytwin::ocp::examples {

namespace {

NodeFunction effort(double weight) {
  return NodeFunction(
      1, [weight](const auto&, const auto*, const auto* u, const auto*, auto* out) { out[0] = weight * u[0] * u[0]; },
      SecondOrder{});
}

}  // namespace

Problem double_integrator(int intervals, double duration) {
  Problem pb;
  pb.state_names = {"position", "velocity"};
  pb.control_names = {"acceleration"};
  Stage st;
  st.name = "move";
  st.dynamics = NodeFunction(
      2,
      [](const auto&, const auto* x, const auto* u, const auto*, auto* xd) {
        xd[0] = x[1];
        xd[1] = u[0];
      },
      SecondOrder{});
  st.intervals = intervals;
  st.duration = duration;
  pb.stages.push_back(std::move(st));
  return pb;
}

Problem min_energy_double_integrator(int intervals) {
  Problem pb = double_integrator(intervals, 1.0);
  pb.stages[0].lagrange = effort(1.0);
  pb.fix_state(0, 0, {0, 0});
  pb.fix_state(0, -1, {1, 0});
  return pb;
}

Problem bryson_denham(int intervals, double l) {
  Problem pb = double_integrator(intervals, 1.0);
  pb.stages[0].lagrange = effort(0.5);
  pb.stages[0].path.push_back(
      {"x_max",
       NodeFunction(
           1, [](const auto&, const auto* x, const auto*, const auto*, auto* o) { o[0] = x[0]; }, SecondOrder{}),
       {-kInf},
       {l}});
  pb.fix_state(0, 0, {0, 1});
  pb.fix_state(0, -1, {0, -1});
  return pb;
}

Problem spring_pendulum(int intervals, InitialGuess* guess, double I, double P, double A) {
  if (intervals < 2 || intervals % 2)
    throw InputError("spring_pendulum: intervals must be even and >= 2 (the half cycle is a node), got " +
                     std::to_string(intervals));
  const double w = 2 * M_PI / P, k_star = I * w * w;
  Problem pb;
  pb.state_names = {"angle", "angular_velocity"};
  pb.control_names = {"torque"};
  pb.parameter_names = {"stiffness"};
  pb.p_lower = {0};
  pb.p_upper = {4 * k_star};  // excludes the third harmonic k = 9 I ω²
  Stage st;
  st.name = "cycle";
  st.dynamics = NodeFunction(
      2,
      [I](const auto&, const auto* x, const auto* u, const auto* p, auto* xd) {
        xd[0] = x[1];
        xd[1] = (u[0] - p[0] * x[0]) / I;
      },
      SecondOrder{});
  st.lagrange = effort(1.0);
  st.intervals = intervals;
  st.duration = P;
  pb.stages.push_back(std::move(st));
  pb.fix_state(0, 0, {A, 0});
  pb.point_constraints.push_back(
      {"half_cycle",
       0,
       intervals / 2,
       NodeFunction(
           1, [](const auto&, const auto* x, const auto*, const auto*, auto* o) { o[0] = x[0]; }, SecondOrder{}),
       {-A},
       {-A}});
  pb.link_constraints.push_back({"periodic",
                                 0,
                                 0,
                                 0,
                                 -1,
                                 LinkFunction(
                                     2,
                                     [](const auto* xa, const auto* xb, const auto*, auto* o) {
                                       o[0] = xb[0] - xa[0];
                                       o[1] = xb[1] - xa[1];
                                     },
                                     SecondOrder{}),
                                 {0, 0},
                                 {0, 0}});
  if (guess) {
    *guess = InitialGuess();
    guess->parameters = {0.25 * k_star};
  }
  return pb;
}

Problem cart_pole_swing_up(int intervals, double duration, double distance, double max_force, double max_travel,
                           const CartPole& cp) {
  Problem pb;
  pb.state_names = {"cart_position", "pole_angle", "cart_velocity", "pole_angular_velocity"};
  pb.control_names = {"force"};
  Stage st;
  st.name = "swing_up";
  st.dynamics = NodeFunction(4, cp, SecondOrder{});
  st.intervals = intervals;
  st.duration = duration;
  st.lagrange = NodeFunction(
      1, [](const auto&, const auto*, const auto* u, const auto*, auto* out) { out[0] = u[0] * u[0]; }, SecondOrder{});
  st.x_lower = {-max_travel, -kInf, -kInf, -kInf};
  st.x_upper = {max_travel, kInf, kInf, kInf};
  st.u_lower = {-max_force};
  st.u_upper = {max_force};
  pb.stages.push_back(std::move(st));
  pb.fix_state(0, 0, {0, 0, 0, 0});
  pb.fix_state(0, -1, {distance, M_PI, 0, 0});
  // ∫u² is O(100) here; states and forces are O(1..20) and need no scaling.
  pb.objective_scale = 100;
  return pb;
}

Model planar_body_model(double body_mass, double stature) {
  const double ref_stature = deleva1996_reference(Sex::Male).stature_m;
  Model m;
  m.name = "planar_body_12dof";
  const Vec3<double> y(0, 1, 0);
  // Adds a segment whose joint sits at `at` in the parent frame; `up`: the
  // segment extends along +z from the joint and its first De Leva endpoint is
  // the far (upper) one; otherwise it hangs along -z from its first endpoint.
  auto add = [&](int parent, double at, const std::string& seg, const std::string& ends, double count, bool up,
                 const std::string& name) {
    const DeLevaRow& r = deleva1996_row(Sex::Male, seg, ends);
    const double L = r.length_mm / 1000 * stature / ref_stature, mass = count * r.mass_pct / 100 * body_mass;
    const double c = (up ? 1 - r.com_pct / 100 : -r.com_pct / 100) * L;
    auto rg = [&](double pct) { return mass * std::pow(pct / 100 * L, 2); };
    const Mat3<double> Ic = Vec3<double>(rg(r.r_sag_pct), rg(r.r_trans_pct), rg(r.r_long_pct)).asDiagonal();
    m.add_body(parent, Transform<double>::translation(Vec3<double>(0, 0, at)), JointType::Revolute, y,
               SpatialInertia<double>::from_com(mass, Vec3<double>(0, 0, c), Ic), name, name + "_flexion");
    return up ? L : -L;
  };
  const double shank = add(-1, 0, "shank", "KJC-AJC", 2, true, "shanks");
  const double thigh = add(0, shank, "thigh", "", 2, true, "thighs");
  const double pelvis = add(1, thigh, "lower_trunk", "", 1, true, "lower_trunk");
  const double abdomen = add(2, pelvis, "middle_trunk", "", 1, true, "middle_trunk");
  const double chest = add(3, abdomen, "upper_trunk", "", 1, true, "upper_trunk");
  add(4, chest, "head", "VERT-CERV", 1, true, "head");
  for (const std::string side : {"_r", "_l"}) {
    const int shoulder = m.nv();
    const double upper = add(4, chest, "upper_arm", "", 1, false, "upper_arm" + side);
    const double fore = add(shoulder, upper, "forearm", "", 1, false, "forearm" + side);
    add(shoulder + 1, fore, "hand", "", 1, false, "hand" + side);
  }
  m.update_inertias();
  m.validate();
  return m;
}

namespace {

// Effort of the squat normalised by each joint's torque capacity (typical peak
// values for an adult, rounded) [N·m], so light distal segments are not driven hard.
const std::vector<double> kSquatTorqueMax = {200, 300, 300, 200, 150, 30, 60, 30, 10, 60, 30, 10};

}  // namespace

Problem squat_to_stand(int intervals, double duration, InitialGuess* guess) {
  ModelDynamics body(planar_body_model());
  Problem pb;
  pb.state_names = body.state_names();
  pb.control_names = body.control_names();
  const int n = body.nu();
  Stage st;
  st.name = "stand_up";
  st.dynamics = body.function();
  st.intervals = intervals;
  st.duration = duration;
  const std::vector<double>& tau_max = kSquatTorqueMax;
  st.lagrange = NodeFunction(
      1,
      [tau_max](const auto&, const auto*, const auto* u, const auto*, auto* out) {
        out[0] = u[0] * u[0] / (tau_max[0] * tau_max[0]);
        for (size_t i = 1; i < tau_max.size(); ++i) out[0] += u[i] * u[i] / (tau_max[i] * tau_max[i]);
      },
      SecondOrder{});
  for (double t : tau_max) {
    st.u_lower.push_back(-t);
    st.u_upper.push_back(t);
  }
  // Joint and speed limits keep the iterates physical (the knee only flexes).
  st.x_lower.assign(2 * n, -15.0);
  st.x_upper.assign(2 * n, 15.0);
  for (int i = 0; i < n; ++i) {
    st.x_lower[i] = i == 1 ? -2.6 : -2.0;
    st.x_upper[i] = i == 1 ? 0.1 : 2.0;
  }
  pb.stages.push_back(std::move(st));
  std::vector<double> start(2 * n, 0.0), end(2 * n, 0.0);
  start[0] = 0.5;
  start[1] = -1.3;
  start[2] = 1.1;
  start[6] = start[9] = 0.3;
  pb.fix_state(0, 0, start);
  pb.fix_state(0, -1, end);
  pb.control_scale = tau_max;
  pb.objective_scale = 0.01;  // the effort integral is O(0.01) here
  if (guess) {
    // Straight line in joint space at constant speed, with the torques that
    // hold each posture against gravity (inverse dynamics at q̇ = q̈ = 0).
    *guess = InitialGuess();
    const Model model = planar_body_model();
    Data data(model);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    for (int k = 0; k <= 10; ++k) {
      const double w = k / 10.0;
      std::vector<double> x(2 * n);
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) {
        q[i] = x[i] = (1 - w) * start[i] + w * end[i];
        x[n + i] = (end[i] - start[i]) / duration;
      }
      const Eigen::VectorXd tau = rnea(model, data, q, zero, zero);
      guess->sample_time.push_back(w * duration);
      guess->sample_states.push_back(x);
      guess->sample_controls.emplace_back(tau.data(), tau.data() + n);
    }
  }
  return pb;
}

Problem squat_to_stand_least_squares(int intervals, double duration, InitialGuess* guess, double velocity_weight) {
  Problem pb = squat_to_stand(intervals, duration, guess);
  Stage& st = pb.stages[0];
  st.lagrange = NodeFunction();
  const int n = static_cast<int>(kSquatTorqueMax.size());
  const double h = duration / intervals, sv = std::sqrt(velocity_weight);
  // ½|r|² at node k with r = sqrt(2 w_k)·[τ/τ_max; sv·q̇] sums to the trapezoidal
  // rule (weights w_k = h, h/2 at both ends) of Σ(τ_i/τ_max,i)² + velocity_weight·Σ q̇_i².
  st.residual = NodeFunction(
      2 * n,
      [n, h, duration, sv](const auto& t, const auto* x, const auto* u, const auto*, auto* r) {
        const double w = std::sqrt(t < 0.5 * h || t > duration - 0.5 * h ? h : 2 * h);
        for (int i = 0; i < n; ++i) {
          r[i] = (w / kSquatTorqueMax[i]) * u[i];
          r[n + i] = (w * sv) * x[n + i];
        }
      },
      SecondOrder{});
  return pb;
}

const std::map<std::string, WorkedExample>& worked_examples() {
  static const std::map<std::string, WorkedExample> all = {
      {"cartpole", {50, "Cart-pole swing-up (Kelly 2017)", [](int n, InitialGuess*) { return cart_pole_swing_up(n); }}},
      {"double-integrator",
       {20, "Minimum-energy double integrator (J* = 12)",
        [](int n, InitialGuess*) { return min_energy_double_integrator(n); }}},
      {"bryson-denham",
       {90, "Bryson-Denham, x <= 1/9 (J* = 4)", [](int n, InitialGuess*) { return bryson_denham(n); }}},
      {"pendulum-spring",
       {40, "Pendulum with a parallel spring (k* = I (2 pi / P)^2, J* = 0)",
        [](int n, InitialGuess* g) { return spring_pendulum(n, g); }}},
      {"squat",
       {20, "12-DoF planar body, squat to stand in 1.2 s (least-squares effort)",
        [](int n, InitialGuess* g) { return squat_to_stand_least_squares(n, 1.2, g); },
        HessianApproximation::GaussNewton, 1e-6, 1}},
      {"squat-effort",
       {20, "12-DoF planar body, squat to stand in 1.2 s (effort integral)",
        [](int n, InitialGuess* g) { return squat_to_stand(n, 1.2, g); }, HessianApproximation::BlockSr1, 1e-6, 1}},
  };
  return all;
}

const WorkedExample& worked_example(const std::string& name) {
  const auto it = worked_examples().find(name);
  if (it != worked_examples().end()) return it->second;
  std::string names;
  for (const auto& [n, e] : worked_examples()) names += (names.empty() ? "" : ", ") + n;
  throw InputError("ocp example: unknown example '" + name + "'; choose one of " + names);
}

HessianApproximation parse_hessian(const std::string& text, HessianApproximation automatic, const std::string& option) {
  if (text == "auto") return automatic;
  if (text == "lbfgs") return HessianApproximation::LimitedMemory;
  if (text == "exact") return HessianApproximation::Exact;
  if (text == "gauss-newton") return HessianApproximation::GaussNewton;
  if (text == "block-sr1") return HessianApproximation::BlockSr1;
  throw InputError(option + ": '" + text + "' is not one of auto, lbfgs, exact, gauss-newton, block-sr1");
}

SolverOptions worked_example_options(const WorkedExample& ex, const std::string& hessian, int max_iterations,
                                     double tolerance, const std::string& option) {
  SolverOptions so;
  so.hessian = parse_hessian(hessian, ex.hessian, option);
  so.max_iterations = max_iterations;
  so.tolerance = tolerance > 0 ? tolerance : ex.tolerance;
  so.integrator.substeps = ex.substeps;
  if (const std::string msg = so.validate(); !msg.empty()) throw InputError("ocp example: " + msg);
  return so;
}

}  // namespace bodytwin::ocp::examples
