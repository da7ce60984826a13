// The whole-body lifting task's initial guess (predict/whole_body_work.hpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include "model/rnea.hpp"
#include "predict/whole_body_work.hpp"

namespace bodytwin::predict::whole_body {

namespace {

/// The grasp pose of the guess: nearest to a stoop posture (hip 1.0, knee
/// 0.15, lumbar 0.45, thoracic 0.2, shoulder 0.9 rad: bent mostly at the hip,
/// as the study's subjects) with the grip on the handle, the feet flat and
/// the centre of mass over the middle of the foot, where a person balances
/// it (minimum-norm Gauss–Newton steps on the hinges; close_loop places the root).
VecX<double> grasp_pose(BodyWork<double>& w, const BodyShared& s) {
  const WholeBodyLifter& b = s.body;
  w.model.I = w.base[0];
  w.q.setZero();
  const double nominal[kHinges] = {1.0, 0.15, 0.0, 0.45, 0.2, 0.0, 0.9, 0.1, 0.0};
  for (int k = 0; k < kHinges; ++k) w.q[b.hinge[k]] = nominal[k];
  const double balance_x = s.heel0.x() + 0.5 * (s.toe0.x() - s.heel0.x());
  auto residual = [&]() {
    close_loop(s, w, false);
    forward_kinematics(w.model, w.data, w.q);
    const Eigen::Vector3d g = point_position(w.data, b.hand_body, b.grip);
    const Eigen::Vector3d c = center_of_mass(w.model, w.data);
    return Eigen::Vector3d(g.x() - s.handle.x(), g.z() - s.handle.z(), c.x() - balance_x);
  };
  for (int it = 0; it < 60; ++it) {
    const Eigen::Vector3d r = residual();
    if (r.norm() < 1e-9) break;
    Eigen::Matrix<double, 3, kHinges> J;
    for (int k = 0; k < kHinges; ++k) {
      const VecX<double> q = w.q;
      w.q[b.hinge[k]] += 1e-6;
      J.col(k) = (residual() - r) / 1e-6;
      w.q = q;
    }
    const Eigen::Matrix<double, kHinges, 1> step = J.transpose() * (J * J.transpose()).ldlt().solve(-r);
    const double scale = std::min(1.0, 0.2 / std::max(1e-12, step.cwiseAbs().maxCoeff()));
    for (int k = 0; k < kHinges; ++k) w.q[b.hinge[k]] += scale * step[k];
  }
  close_loop(s, w, false);
  return w.q;
}

/// Activations that move the body along (q, q̇, q̈) with the feet held: the
/// ground's 3 forces take the root rows of the inverse dynamics, the hinges
/// the rest, each split into its agonist (clamped to [0, 1]).
std::vector<double> path_activations(BodyShared& s, BodyWork<double>& w, int box, const VecX<double>& q,
                                     const VecX<double>& qd, const VecX<double>& qdd, const double* p, int nu) {
  const WholeBodyLifter& b = s.body;
  std::vector<double> x(kStates, 0.0), u(nu, 0.0);
  for (int j = 0; j < kHinges; ++j) {
    x[j] = q[kRoot + j];
    x[kHinges + j] = qd[kRoot + j];
  }
  load_state(s, w, box, x.data(), u.data(), p, true);  // muscle torques at zero activation, exo torques
  const VecX<double> tau0 = w.tau;
  const VecX<double> need_all = rnea(w.model, w.data, w.q, w.qd, qdd) - tau0;  // muscles + ground
  accelerations(s, w);                                                         // fills the constraint Jacobian G
  const MatX<double>& G = w.cd().G;
  const std::array<int, 3> root{b.root_x, b.root_z, b.root_pitch};
  Eigen::Matrix3d Gr;
  Eigen::Vector3d gr;
  for (int j = 0; j < 3; ++j) {
    gr[j] = need_all[root[j]];
    for (int r = 0; r < 3; ++r) Gr(r, j) = G(r, root[j]);
  }
  const Eigen::Vector3d lambda = Gr.transpose().colPivHouseholderQr().solve(gr);
  const VecX<double> need = need_all - G.transpose() * lambda;
  for (size_t m = 0; m < b.drives.size(); ++m) {
    const MuscleDrive& d = b.drives[m];
    const TorqueMuscle& mu = b.muscles.muscles[d.muscle];
    const double full =
        d.gain * (mu.joint_torque(q[d.dof], qd[d.dof], 1.0) - mu.joint_torque(q[d.dof], qd[d.dof], 0.0));
    u[m] = std::clamp(need[d.dof] / full, 0.0, 1.0);
  }
  return u;
}

}  // namespace

/// Initial guess: a smooth joint-space path upright → grasp pose (bend),
/// held (pause), back (lift), the root placing the feet on their points at
/// every sample (close_loop), velocities and accelerations by finite differences, and
/// the activations of that motion (path_activations): close to a trajectory
/// of the dynamics, so the shooting intervals start near continuity.
void body_guess(BodyShared& s, const WholeBodyLiftingOptions& o, int nu, InitialGuess& guess) {
  BodyWork<double>& w = s.work.d;
  const VecX<double> grasp = grasp_pose(w, s);
  const int per_stage = 10;
  const std::vector<double> p = guess.parameters;
  const double* pp = p.empty() ? nullptr : p.data();
  auto pose = [&](int stage, double r) {
    r = std::clamp(r, 0.0, 1.0);
    const double f = stage == 0 ? r * r * (3 - 2 * r) : stage == 1 ? 1.0 : 1 - r * r * (3 - 2 * r);
    w.q = f * grasp;
    close_loop(s, w, false);
    return VecX<double>(w.q);
  };
  double t0 = 0;
  for (int k = 0; k < 3; ++k) {
    const double T = o.lifting.durations[k], h = 1e-3;
    for (int j = k == 0 ? 0 : 1; j <= per_stage; ++j) {
      const double r = static_cast<double>(j) / per_stage;
      const VecX<double> q = pose(k, r), qa = pose(k, r - h), qb = pose(k, r + h);
      // One-sided at the stage ends (the smoothstep has zero slope there).
      const VecX<double> qd = (qb - qa) / ((std::min(1.0, r + h) - std::max(0.0, r - h)) * T);
      const VecX<double> qdd =
          j == 0 || j == per_stage ? VecX<double>::Zero(kDofs) : VecX<double>((qb - 2 * q + qa) / (h * h * T * T));
      std::vector<double> x(kStates);
      for (int j = 0; j < kHinges; ++j) {
        x[j] = q[kRoot + j];
        x[kHinges + j] = qd[kRoot + j];
      }
      guess.sample_time.push_back(t0 + r * T);
      guess.sample_states.push_back(x);
      guess.sample_controls.push_back(path_activations(s, w, k == 2 ? 1 : 0, q, qd, qdd, pp, nu));
    }
    t0 += T;
  }
}

}  // namespace bodytwin::predict::whole_body
