#include "calib/inverse_kinematics.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::calib {

namespace {

/// A model marker with the trial marker it is fitted to.
struct Pair {
  int model_marker = -1;
  int trial_marker = -1;
  double sqrt_weight = 1;
};

/// One visible marker of one frame.
struct Target {
  std::string name;  ///< the model marker's
  int body = -1;
  Eigen::Vector3d local, measured;
  double sqrt_weight = 1;
};

/// r = √w (p(q) − x) for every target, 3 rows each (sagittal: the x and z
/// rows only); the Jacobian is the point Jacobian (RBDA eq. 3.39,
/// model/kinematics.hpp) times √w.
class MarkerCost : public ceres::CostFunction {
 public:
  MarkerCost(const Model& model, Data& data, const std::vector<Target>& targets, bool sagittal)
      : model_(model), data_(data), targets_(targets) {
    axes_ = sagittal ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
    set_num_residuals(static_cast<int>(axes_.size() * targets.size()));
    mutable_parameter_block_sizes()->push_back(model.nv());
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int nv = model_.nv();
    const Eigen::Map<const Eigen::VectorXd> q(parameters[0], nv);
    forward_kinematics(model_, data_, q);
    const size_t na = axes_.size();
    for (size_t k = 0; k < targets_.size(); ++k) {
      const Target& t = targets_[k];
      const Eigen::Vector3d r = t.sqrt_weight * (point_position(data_, t.body, t.local) - t.measured);
      for (size_t a = 0; a < na; ++a) residuals[na * k + a] = r[axes_[a]];
      if (jacobians && jacobians[0]) {
        point_jacobian6(model_, data_, t.body, Eigen::Vector3d(t.local), J6_);
        for (size_t a = 0; a < na; ++a)
          for (int j = 0; j < nv; ++j) jacobians[0][(na * k + a) * nv + j] = t.sqrt_weight * J6_(3 + axes_[a], j);
      }
    }
    return true;
  }

 private:
  const Model& model_;
  Data& data_;
  const std::vector<Target>& targets_;
  std::vector<int> axes_;  ///< the lab axes fitted
  mutable Eigen::MatrixXd J6_;
};

/// The model's markers that the trial has, with their weights.
std::vector<Pair> pair_markers(const Model& model, const Recording& trial, const IkOptions& o,
                               std::vector<std::string>& warnings) {
  std::vector<Pair> pairs;
  std::string unused;
  for (const auto& m : trial.markers)
    if (model.marker_index(m.name) < 0) unused += (unused.empty() ? "" : ", ") + m.name;
  for (int i = 0; i < static_cast<int>(model.markers.size()); ++i) {
    const int t = trial.find_marker(model.markers[i].name);
    if (t < 0) continue;
    const auto w = o.weights.find(model.markers[i].name);
    pairs.push_back({i, t, std::sqrt(w == o.weights.end() ? o.default_weight : w->second)});
  }
  if (!unused.empty()) warnings.push_back(trial.source + ": markers not in the model, not fitted: " + unused);
  if (static_cast<int>(pairs.size()) < o.min_markers) {
    std::string model_names;
    for (const auto& m : model.markers) model_names += (model_names.empty() ? "" : ", ") + m.name;
    throw InputError(trial.source + ": only " + std::to_string(pairs.size()) + " of the model's markers (" +
                     (model_names.empty() ? "none: scale the model with a marker set" : model_names) +
                     ") are in the trial; IK needs at least " + std::to_string(o.min_markers) +
                     " (rename the trial's markers or scale the model with the trial's marker set)");
  }
  return pairs;
}

std::vector<Target> frame_targets(const Model& model, const Recording& trial, const std::vector<Pair>& pairs,
                                  Eigen::Index f) {
  std::vector<Target> targets;
  for (const Pair& p : pairs) {
    const Marker& m = trial.markers[p.trial_marker];
    if (!m.visible(f)) continue;
    const auto& mk = model.markers[p.model_marker];
    targets.push_back({mk.name, mk.body, mk.position, m.at(f), p.sqrt_weight});
  }
  return targets;
}

struct Fit {
  double cost = 0;
  int iterations = 0;
  bool converged = false;
};

/// One Ceres solve from q (updated in place), joint limits as bounds, the
/// `held` DoFs constant.
Fit solve_frame(const Model& model, Data& data, const std::vector<Target>& targets, const IkOptions& o,
                const std::vector<int>& held, Eigen::VectorXd& q) {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new MarkerCost(model, data, targets, o.sagittal), nullptr, q.data());
  if (!held.empty()) problem.SetManifold(q.data(), new ceres::SubsetManifold(model.nv(), held));
  for (int j = 0; j < model.nv(); ++j) {
    if (std::isfinite(model.q_min[j])) problem.SetParameterLowerBound(q.data(), j, model.q_min[j]);
    if (std::isfinite(model.q_max[j])) problem.SetParameterUpperBound(q.data(), j, model.q_max[j]);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-10;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  return {s.final_cost, static_cast<int>(s.iterations.size()) - 1, s.termination_type == ceres::CONVERGENCE};
}

/// The first frame's start: the pelvis on the markers' centroid, facing each
/// of four headings (about the vertical root DoF); the best fit is kept.
/// A sagittal fit keeps the one heading that faces +x.
Fit solve_first_frame(const Model& model, Data& data, const std::vector<Target>& targets, const IkOptions& o,
                      const std::vector<int>& held, Eigen::VectorXd& q) {
  const int tx = model.dof_index("root_tx"), ty = model.dof_index("root_ty"), tz = model.dof_index("root_tz");
  const int yaw = o.sagittal ? -1 : model.dof_index("root_rotation");
  Fit best{HUGE_VAL, 0, false};
  Eigen::VectorXd best_q = q;
  for (int heading = 0; heading < (yaw >= 0 ? 4 : 1); ++heading) {
    Eigen::VectorXd start = q;
    if (yaw >= 0) start[yaw] = heading * M_PI / 2;
    if (tx >= 0 && ty >= 0 && tz >= 0) {
      forward_kinematics(model, data, start);
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      for (const Target& t : targets) shift += t.measured - point_position(data, t.body, t.local);
      shift /= static_cast<double>(targets.size());
      start[tx] += shift.x();
      if (!o.sagittal) start[ty] += shift.y();
      start[tz] += shift.z();
    }
    const Fit f = solve_frame(model, data, targets, o, held, start);
    if (f.cost < best.cost) {
      best = f;
      best_q = start;
    }
  }
  q = best_q;
  return best;
}

/// Marker errors of the fit; a sagittal fit's errors are in the x–z plane.
void frame_errors(const Model& model, Data& data, const std::vector<Target>& targets, const Eigen::VectorXd& q,
                  bool sagittal, IkFrame& out) {
  forward_kinematics(model, data, q);
  double ss = 0;
  for (size_t k = 0; k < targets.size(); ++k) {
    Eigen::Vector3d d = point_position(data, targets[k].body, targets[k].local) - targets[k].measured;
    if (sagittal) d.y() = 0;
    const double e = d.norm();
    ss += e * e;
    if (e >= out.max) {
      out.max = e;
      out.worst = targets[k].name;
    }
  }
  out.rms = std::sqrt(ss / static_cast<double>(targets.size()));
}

void summarise(IkSummary& s) {
  std::vector<double> rms;
  int unsolved = 0, unconverged = 0;
  for (const auto& f : s.frames) {
    if (!f.solved) {
      ++unsolved;
      continue;
    }
    rms.push_back(f.rms);
    s.worst_rms = std::max(s.worst_rms, f.rms);
    if (!f.converged) ++unconverged;
  }
  s.solved = static_cast<int>(rms.size());
  s.converged = s.solved - unconverged;
  if (!rms.empty()) {
    std::nth_element(rms.begin(), rms.begin() + rms.size() / 2, rms.end());
    s.median_rms = rms[rms.size() / 2];
  }
  if (unsolved > 0)
    s.warnings.push_back(std::to_string(unsolved) + " frames had too few markers and were not solved (q is NaN)");
  if (unconverged > 0)
    s.warnings.push_back(std::to_string(unconverged) +
                         " frames stopped at the iteration limit before Ceres reported convergence");
}

}  // namespace

MarkerPlacement place_markers(const Model& model, const Recording& trial, long frame, const IkOptions& options) {
  IkOptions o = options;
  o.first_frame = o.last_frame = frame;
  const IkSummary fit = inverse_kinematics(model, trial, o);
  if (!fit.frames.at(0).solved)
    throw InputError(trial.source + ": " + frame_text(frame) +
                     " has too few markers to place the model's markers; give a standing frame that sees them");
  MarkerPlacement p;
  p.model = model;
  p.before = fit.frames[0];
  Data data(model);
  forward_kinematics(model, data, Eigen::VectorXd(fit.q.row(0).transpose()));
  for (auto& mk : p.model.markers) {
    const int t = trial.find_marker(mk.name);
    if (t < 0 || mk.body < 0 || !trial.markers[t].visible(frame)) continue;
    const Eigen::Vector3d now = point_position(data, mk.body, mk.position);
    Eigen::Vector3d target = trial.markers[t].at(frame);
    if (o.sagittal) target.y() = now.y();
    const double move = (target - now).norm();
    if (move > p.largest) p.largest = move, p.largest_marker = mk.name;
    mk.position = data.X_0[mk.body].E * (target - data.X_0[mk.body].r);  // world -> body frame
    ++p.moved;
  }
  return p;
}

std::vector<int> out_of_plane_dofs(const Model& model) {
  Data data(model);
  forward_kinematics(model, data, Eigen::VectorXd::Zero(model.nv()));
  std::vector<int> out;
  for (int j = 0; j < model.nv(); ++j) {
    const Eigen::Vector3d a = data.X_0[j].E.transpose() * model.axis[j];  // world axis at q = 0
    // A hinge about y, or a slide in the x–z plane, keeps points in their plane.
    const bool planar =
        model.joint_type[j] == JointType::Revolute ? std::abs(a.y()) > 1 - 1e-9 : std::abs(a.y()) < 1e-9;
    if (!planar) out.push_back(j);
  }
  return out;
}

std::string IkOptions::validate() const {
  if (!(default_weight > 0 && std::isfinite(default_weight))) return "default marker weight must be > 0";
  for (const auto& [name, w] : weights)
    if (!(w >= 0 && std::isfinite(w))) return "weight of marker '" + name + "' must be >= 0";
  if (min_markers < 1) return "min_markers must be >= 1";
  if (!(min_fraction >= 0 && min_fraction <= 1)) return "min_fraction must lie in [0, 1]";
  if (first_frame < 0 || (last_frame >= 0 && last_frame < first_frame))
    return "frames: give 0 <= first <= last (0-based)";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  return "";
}

IkSummary inverse_kinematics(const Model& model, const Recording& trial, const IkOptions& o, const Progress& progress) {
  if (const std::string bad = o.validate(); !bad.empty()) throw InputError("inverse kinematics: " + bad);
  IkSummary s;
  const std::vector<Pair> pairs = pair_markers(model, trial, o, s.warnings);
  for (const Pair& p : pairs) s.markers.push_back(model.markers[p.model_marker].name);
  const Eigen::Index last =
      o.last_frame < 0 ? trial.frames() - 1 : std::min<Eigen::Index>(o.last_frame, trial.frames() - 1);
  if (o.first_frame > last)
    throw InputError(trial.source + ": frames from " + std::to_string(o.first_frame) + ": the trial has " +
                     std::to_string(trial.frames()) + " frames (0-based)");
  s.dofs = model.dof_name;
  const Eigen::Index n = last - o.first_frame + 1;
  s.q = Eigen::MatrixXd::Constant(n, model.nv(), NAN);
  Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nv());
  for (int j = 0; j < model.nv(); ++j) q[j] = std::clamp(0.0, model.q_min[j], model.q_max[j]);
  const std::vector<int> held = o.sagittal ? out_of_plane_dofs(model) : std::vector<int>{};
  for (const int j : held) {
    q[j] = 0;  // a limit range that excludes 0 would not be planar: refuse it
    if (!(model.q_min[j] <= 0 && model.q_max[j] >= 0))
      throw InputError("inverse kinematics: sagittal plane: DoF '" + model.dof_name[j] +
                       "' must be held at 0 but its limits exclude 0 (widen them in the model)");
    s.held.push_back(model.dof_name[j]);
  }
  bool started = false;
  const int needed =
      std::max(o.min_markers, static_cast<int>(std::ceil(o.min_fraction * static_cast<double>(pairs.size()))));
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::Index f = o.first_frame + r;
    IkFrame fr;
    fr.time = trial.time[f];
    const std::vector<Target> targets = frame_targets(model, trial, pairs, f);
    fr.markers = static_cast<int>(targets.size());
    if (fr.markers >= needed) {
      const Fit fit =
          started ? solve_frame(model, data, targets, o, held, q) : solve_first_frame(model, data, targets, o, held, q);
      started = true;
      fr.solved = true;
      fr.iterations = fit.iterations;
      fr.converged = fit.converged;
      frame_errors(model, data, targets, q, o.sagittal, fr);
      s.q.row(r) = q.transpose();
    }
    s.frames.push_back(fr);
    if (progress && (r + 1) % std::max<Eigen::Index>(1, n / 10) == 0)
      report(progress, "inverse kinematics: frame " + std::to_string(r + 1) + " of " + std::to_string(n) +
                           ", marker RMS " + format_significant(1e3 * fr.rms, 3) + " mm");
  }
  summarise(s);
  return s;
}

}  // namespace bodytwin::calib
