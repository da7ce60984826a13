// Robust (Huber) Ceres refinement of SCoRE, sphere-fit and SARA estimates.
#include "calib/joint_centre_refine.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

// r = R_p c_p − R_d c_d + (t_p − t_d); ∂r/∂c_p = R_p, ∂r/∂c_d = −R_d.
class ScoreFrameCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  ScoreFrameCost(const Eigen::Matrix3d& Rp, const Eigen::Matrix3d& Rd, const Eigen::Vector3d& d)
      : Rp_(Rp), Rd_(Rd), d_(d) {}
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> cp(x[0]), cd(x[1]);
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = Rp_ * cp - Rd_ * cd + d_;
    using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    if (jacobians && jacobians[0]) {
      Eigen::Map<RowMat3> J(jacobians[0]);
      J = Rp_;
    }
    if (jacobians && jacobians[1]) {
      Eigen::Map<RowMat3> J(jacobians[1]);
      J = -Rd_;
    }
    return true;
  }

 private:
  Eigen::Matrix3d Rp_, Rd_;
  Eigen::Vector3d d_;
};

// Residual j = |v_j − c| − ρ_j for the markers visible in one frame. Parameter
// blocks: the centre (3), then each visible marker's radius (1).
class SphereFrameCost final : public ceres::CostFunction {
 public:
  explicit SphereFrameCost(std::vector<Eigen::Vector3d> v) : v_(std::move(v)) {
    set_num_residuals(static_cast<int>(v_.size()));
    mutable_parameter_block_sizes()->push_back(3);
    for (size_t j = 0; j < v_.size(); ++j) mutable_parameter_block_sizes()->push_back(1);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> c(x[0]);
    const int m = static_cast<int>(v_.size());
    for (int j = 0; j < m; ++j) {
      const Eigen::Vector3d d = v_[j] - c;
      const double len = d.norm();
      residuals[j] = len - x[1 + j][0];
      if (!jacobians) continue;
      if (jacobians[0])
        for (int a = 0; a < 3; ++a) jacobians[0][3 * j + a] = len > 0 ? -d(a) / len : 0.0;
      for (int q = 0; q < m; ++q)
        if (jacobians[1 + q]) jacobians[1 + q][j] = q == j ? -1.0 : 0.0;
    }
    return true;
  }

 private:
  std::vector<Eigen::Vector3d> v_;
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  return v[mid];
}

double huber_scale(const std::vector<double>& start_residuals, const RefineOptions& o) {
  if (o.huber_scale > 0) return o.huber_scale;
  // A floor keeps δ meaningful on noise-free data (1 µm).
  return std::max(o.huber_factor * median_of(start_residuals), 1e-6);
}

ceres::Solver::Options solver_options(const RefineOptions& o, bool dense_normal) {
  ceres::Solver::Options s;
  s.linear_solver_type = dense_normal ? ceres::DENSE_NORMAL_CHOLESKY : ceres::DENSE_QR;
  s.max_num_iterations = o.max_iterations;
  s.function_tolerance = o.function_tolerance;
  s.num_threads = o.num_threads;
  s.logging_type = ceres::SILENT;
  s.minimizer_progress_to_stdout = false;
  return s;
}

RefineSummary summarise(const ceres::Solver::Summary& s, double delta, const std::vector<double>& final_norms,
                        const std::vector<int>& frame_of_block, int frames) {
  RefineSummary r;
  switch (s.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      r.status = RefineSummary::Status::Converged;
      break;
    case ceres::NO_CONVERGENCE:
      r.status = RefineSummary::Status::NoConvergence;
      break;
    default:
      r.status = RefineSummary::Status::Failed;
      break;
  }
  r.message = s.message;
  r.iterations = static_cast<int>(s.iterations.size()) - 1;
  r.initial_cost = s.initial_cost;
  r.final_cost = s.final_cost;
  r.huber_scale = delta;
  r.weights = Eigen::VectorXd::Zero(frames);
  for (size_t b = 0; b < frame_of_block.size(); ++b) {
    const double w = final_norms[b] > delta ? delta / final_norms[b] : 1.0;
    r.weights(frame_of_block[b]) = w;
    r.downweighted_frames += w < 1.0;
  }
  return r;
}

void check_options(const RefineOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("refinement options: " + why);
}

}  // namespace

std::string RefineOptions::validate() const {
  if (!(huber_scale >= 0)) return "huber_scale must be >= 0 (0 = automatic)";
  if (huber_scale == 0 && !(huber_factor > 0)) return "huber_factor must be > 0";
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (!(function_tolerance > 0)) return "function_tolerance must be > 0";
  if (num_threads < 1) return "num_threads must be >= 1";
  return {};
}

std::string RefineSummary::brief() const {
  std::ostringstream s;
  s << (status == Status::Converged       ? "converged"
        : status == Status::NoConvergence ? "not converged"
                                          : "failed")
    << " after " << iterations << " iterations, cost " << initial_cost << " -> " << final_cost << " m^2, Huber "
    << huber_scale * 1e3 << " mm, " << downweighted_frames << " frames down-weighted";
  return s.str();
}

RefineSummary refine_score(const SegmentPoses& parent, const SegmentPoses& child, Eigen::Vector3d& c_parent,
                           Eigen::Vector3d& c_child, const RefineOptions& options) {
  check_options(options);
  const Eigen::VectorXd start = score_residuals(parent, child, c_parent, c_child);
  std::vector<double> start_norms;
  std::vector<int> frame_of_block;
  for (Eigen::Index i = 0; i < start.size(); ++i)
    if (std::isfinite(start(i))) {
      start_norms.push_back(start(i));
      frame_of_block.push_back(static_cast<int>(i));
    }
  if (frame_of_block.empty()) throw NumericalError("refinement: no frame has poses of both segments");
  const double delta = huber_scale(start_norms, options);
  ceres::HuberLoss loss(delta);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  double cp[3] = {c_parent.x(), c_parent.y(), c_parent.z()}, cd[3] = {c_child.x(), c_child.y(), c_child.z()};
  for (int i : frame_of_block)
    problem.AddResidualBlock(new ScoreFrameCost(parent.R[i], child.R[i], parent.t[i] - child.t[i]), &loss, cp, cd);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options, true), &problem, &summary);
  if (summary.IsSolutionUsable()) {
    c_parent = Eigen::Vector3d(cp);
    c_child = Eigen::Vector3d(cd);
  }
  const Eigen::VectorXd fin = score_residuals(parent, child, c_parent, c_child);
  std::vector<double> fin_norms;
  for (int i : frame_of_block) fin_norms.push_back(fin(i));
  return summarise(summary, delta, fin_norms, frame_of_block, parent.frames());
}

RefineSummary refine_sphere(const std::vector<Eigen::Matrix3Xd>& points, Eigen::Vector3d& center,
                            Eigen::VectorXd& radius, const RefineOptions& options) {
  check_options(options);
  if (points.empty() || radius.size() != static_cast<Eigen::Index>(points.size()))
    throw InputError("sphere refinement: one radius per marker is needed");
  const int n = static_cast<int>(points[0].cols());
  const auto frame_norm = [&](int i, const Eigen::Vector3d& c, const Eigen::VectorXd& r) {
    double s = 0;
    for (size_t k = 0; k < points.size(); ++k)
      if (points[k].col(i).allFinite()) s += std::pow((points[k].col(i) - c).norm() - r(k), 2);
    return std::sqrt(s);
  };
  std::vector<double> start_norms;
  std::vector<int> frame_of_block;
  for (int i = 0; i < n; ++i) {
    bool any = false;
    for (const auto& p : points) any = any || p.col(i).allFinite();
    if (!any) continue;
    frame_of_block.push_back(i);
    start_norms.push_back(frame_norm(i, center, radius));
  }
  if (frame_of_block.empty()) throw NumericalError("sphere refinement: no child marker is visible with a parent pose");
  const double delta = huber_scale(start_norms, options);
  ceres::HuberLoss loss(delta);
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  double c[3] = {center.x(), center.y(), center.z()};
  std::vector<double> rho(radius.data(), radius.data() + radius.size());
  for (int i : frame_of_block) {
    std::vector<Eigen::Vector3d> v;
    std::vector<double*> blocks{c};
    for (size_t k = 0; k < points.size(); ++k)
      if (points[k].col(i).allFinite()) {
        v.push_back(points[k].col(i));
        blocks.push_back(&rho[k]);
      }
    problem.AddResidualBlock(new SphereFrameCost(std::move(v)), &loss, blocks);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options, false), &problem, &summary);
  if (summary.IsSolutionUsable()) {
    center = Eigen::Vector3d(c);
    radius = Eigen::Map<const Eigen::VectorXd>(rho.data(), static_cast<Eigen::Index>(rho.size()));
  }
  std::vector<double> fin_norms;
  for (int i : frame_of_block) fin_norms.push_back(frame_norm(i, center, radius));
  return summarise(summary, delta, fin_norms, frame_of_block, n);
}

RefineSummary refine_sara(const SegmentPoses& parent, const SegmentPoses& child, SaraFit& fit,
                          const RefineOptions& options) {
  // The hinge leaves the SCoRE cost flat along the axis; Levenberg–Marquardt's
  // damping keeps the step there at ~0, so the robust weights are well defined.
  Eigen::Vector3d cp = fit.point_parent, cd = fit.point_child;
  RefineSummary s = refine_score(parent, child, cp, cd, options);
  if (s.usable()) fit = sara_fit(parent, child, s.weights);
  return s;
}

}  // namespace bodytwin::calib
