// Closed-form centres of rotation: SCoRE and the Gamage–Lasenby sphere fit.
#include "calib/joint_centre.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double weight_of(const Eigen::VectorXd& w, Eigen::Index i) { return w.size() ? w(i) : 1.0; }

void check_lengths(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w) {
  if (parent.frames() != child.frames())
    throw InputError("joint centre: parent and child have different frame counts (" + std::to_string(parent.frames()) +
                     " vs " + std::to_string(child.frames()) + ")");
  if (w.size() && w.size() != parent.frames())
    throw InputError("joint centre: frame weights have " + std::to_string(w.size()) + " entries for " +
                     std::to_string(parent.frames()) + " frames");
}

}  // namespace

PoseSystem accumulate_pose_system(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w) {
  check_lengths(parent, child, w);
  PoseSystem s;
  Eigen::Matrix3d off = Eigen::Matrix3d::Zero();  // Σ w R_pᵀ R_d
  double wsum = 0;
  for (int i = 0; i < parent.frames(); ++i) {
    const double wi = weight_of(w, i);
    if (!(wi > 0) || !parent.valid[i] || !child.valid[i]) continue;
    const Eigen::Vector3d b = child.t[i] - parent.t[i];
    off.noalias() += wi * parent.R[i].transpose() * child.R[i];
    s.rhs.head<3>().noalias() += wi * parent.R[i].transpose() * b;
    s.rhs.tail<3>().noalias() -= wi * child.R[i].transpose() * b;
    wsum += wi;
    ++s.frames;
  }
  // AᵀA = [I  −R_pᵀR_d; −R_dᵀR_p  I] per frame.
  s.normal.topLeftCorner<3, 3>() = wsum * Eigen::Matrix3d::Identity();
  s.normal.bottomRightCorner<3, 3>() = wsum * Eigen::Matrix3d::Identity();
  s.normal.topRightCorner<3, 3>() = -off;
  s.normal.bottomLeftCorner<3, 3>() = -off.transpose();
  s.weight = wsum;
  return s;
}

Eigen::Matrix<double, 6, 1> pose_system_singular_values(const PoseSystem& s) {
  if (!(s.weight > 0)) return Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(s.normal / s.weight, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
}

PoseSystem compensate_pose_noise(const PoseSystem& system, const SegmentPoses& parent, const SegmentPoses& child) {
  const auto shrink = [](const SegmentPoses& p) -> Eigen::Matrix3d {
    const Eigen::Matrix3d S = rotation_noise_covariance(p.geometry, marker_noise_variance(p));
    return Eigen::Matrix3d::Identity() + 0.5 * (S - S.trace() * Eigen::Matrix3d::Identity());
  };
  const Eigen::Matrix3d Mp_inv = shrink(parent).inverse(), Md_inv = shrink(child).inverse();
  PoseSystem s = system;
  s.normal.topRightCorner<3, 3>() = Mp_inv * system.normal.topRightCorner<3, 3>() * Md_inv;
  s.normal.bottomLeftCorner<3, 3>() = s.normal.topRightCorner<3, 3>().transpose();
  s.rhs.head<3>() = Mp_inv * system.rhs.head<3>();
  s.rhs.tail<3>() = Md_inv * system.rhs.tail<3>();
  return s;
}

ScoreFit score_fit(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w, bool compensate) {
  const PoseSystem raw = accumulate_pose_system(parent, child, w);
  const PoseSystem s = compensate ? compensate_pose_noise(raw, parent, child) : raw;
  if (s.frames < 2)
    throw NumericalError("SCoRE: fewer than 2 frames with poses of both segments; check the markers' visibility");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(s.normal / s.weight);
  const Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();
  if (!(lambda(0) > 1e-14 * lambda(5)))
    throw NumericalError("SCoRE: the stacked pose system is singular (no relative rotation between the segments)");
  ScoreFit f;
  const Eigen::Matrix<double, 6, 1> x =
      eig.eigenvectors() * (eig.eigenvectors().transpose() * (s.rhs / s.weight)).cwiseQuotient(lambda);
  f.centre_parent = x.head<3>();
  f.centre_child = x.tail<3>();
  f.singular_values = lambda.cwiseMax(0.0).cwiseSqrt();
  return f;
}

Eigen::VectorXd score_residuals(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::Vector3d& c_parent,
                                const Eigen::Vector3d& c_child) {
  check_lengths(parent, child, {});
  Eigen::VectorXd r = Eigen::VectorXd::Constant(parent.frames(), kNaN);
  for (int i = 0; i < parent.frames(); ++i)
    if (parent.valid[i] && child.valid[i])
      r(i) = (parent.R[i] * c_parent + parent.t[i] - child.R[i] * c_child - child.t[i]).norm();
  return r;
}

std::vector<Eigen::Matrix3Xd> markers_in_parent_frame(const SegmentPoses& parent,
                                                      const std::vector<MarkerTrajectory>& child_markers) {
  std::vector<Eigen::Matrix3Xd> out;
  for (const auto& m : child_markers) {
    if (m.rows() != parent.frames())
      throw InputError("joint centre: child marker trajectory has " + std::to_string(m.rows()) + " frames, parent " +
                       std::to_string(parent.frames()));
    Eigen::Matrix3Xd v = Eigen::Matrix3Xd::Constant(3, m.rows(), kNaN);
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (parent.valid[i] && m.row(i).allFinite())
        v.col(i) = parent.R[i].transpose() * (m.row(i).transpose() - parent.t[i]);
    out.push_back(std::move(v));
  }
  return out;
}

namespace {

// Per-marker weighted moments of the points about a common origin o (the
// Gamage–Lasenby formulas are translation invariant; centring avoids
// cancellation in mean(|v|² v) − mean(|v|²) v̄).
struct MarkerMoments {
  double weight = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // mean(v vᵀ)
  double sq = 0;                                     // mean(|v|²)
  Eigen::Vector3d third = Eigen::Vector3d::Zero();   // mean(|v|² v)
};

MarkerMoments moments(const Eigen::Matrix3Xd& p, const Eigen::VectorXd& w, const Eigen::Vector3d& o) {
  MarkerMoments m;
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    const double wi = weight_of(w, i);
    if (!(wi > 0) || !p.col(i).allFinite()) continue;
    const Eigen::Vector3d v = p.col(i) - o;
    const double s = v.squaredNorm();
    m.weight += wi;
    m.mean += wi * v;
    m.second.noalias() += wi * v * v.transpose();
    m.sq += wi * s;
    m.third += wi * s * v;
  }
  if (m.weight > 0) {
    m.mean /= m.weight;
    m.second /= m.weight;
    m.sq /= m.weight;
    m.third /= m.weight;
  }
  return m;
}

// Radii (weighted mean distance) and σ̂² of the radial residuals about c (relative to o).
double radial_variance(const std::vector<Eigen::Matrix3Xd>& points, const Eigen::VectorXd& w, const Eigen::Vector3d& c,
                       Eigen::VectorXd& radius) {
  radius.resize(points.size());
  double sum = 0, wtot = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    double wk = 0, d1 = 0, d2 = 0;
    for (Eigen::Index i = 0; i < points[k].cols(); ++i) {
      const double wi = weight_of(w, i);
      if (!(wi > 0) || !points[k].col(i).allFinite()) continue;
      const double d = (points[k].col(i) - c).norm();
      wk += wi;
      d1 += wi * d;
      d2 += wi * d * d;
    }
    radius(k) = wk > 0 ? d1 / wk : kNaN;
    if (wk > 0) sum += d2 - d1 * d1 / wk;  // Σ w (d − d̄)²
    wtot += wk;
  }
  // Degrees of freedom: one radius per marker and the 3 centre coordinates.
  const double dof = wtot - static_cast<double>(points.size()) - 3.0;
  return dof > 0 ? sum / dof : 0.0;
}

}  // namespace

SphereFit sphere_fit(const std::vector<Eigen::Matrix3Xd>& points, const Eigen::VectorXd& w,
                     const SphereFitOptions& options) {
  if (points.empty()) throw NumericalError("sphere fit: no markers on the moving segment");
  // Common origin: mean of all visible points.
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  double n = 0;
  for (const auto& p : points)
    for (Eigen::Index i = 0; i < p.cols(); ++i)
      if (p.col(i).allFinite()) {
        o += p.col(i);
        n += 1;
      }
  if (n < 4) throw NumericalError("sphere fit: fewer than 4 marker positions are visible");
  o /= n;

  std::vector<MarkerMoments> mom;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero(), mean_sum = Eigen::Vector3d::Zero();
  int used = 0;
  for (const auto& p : points) {
    mom.push_back(moments(p, w, o));
    const MarkerMoments& m = mom.back();
    if (!(m.weight > 0)) continue;
    A += 2.0 * (m.second - m.mean * m.mean.transpose());
    b += m.third - m.sq * m.mean;
    mean_sum += m.mean;
    ++used;
  }
  if (used == 0) throw NumericalError("sphere fit: no marker of the moving segment is visible with a parent pose");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  SphereFit f;
  f.min_eigenvalue = eig.eigenvalues()(0) / (2.0 * used);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(2)) || !(eig.eigenvalues()(0) > 0))
    throw NumericalError(
        "sphere fit: the markers do not move on a sphere (no rotation about a point); record more motion");
  const auto solve = [&](const Eigen::Vector3d& rhs) -> Eigen::Vector3d {
    return eig.eigenvectors() * (eig.eigenvectors().transpose() * rhs).cwiseQuotient(eig.eigenvalues());
  };
  Eigen::Vector3d c = solve(b);
  if (options.bias_compensation) {
    f.converged = false;
    for (f.iterations = 1; f.iterations <= options.max_iterations; ++f.iterations) {
      Eigen::VectorXd r;
      const double s2 = radial_variance(points, w, c + o, r);
      // Halvorsen 2003: b_corr = b − 2σ̂² Σ_k (v̄_k − c).
      const Eigen::Vector3d c_new = solve(b - 2.0 * s2 * (mean_sum - used * c));
      const double step = (c_new - c).norm();
      c = c_new;
      if (step < options.tolerance) {
        f.converged = true;
        break;
      }
    }
    f.iterations = std::min(f.iterations, options.max_iterations);
  }
  f.center = c + o;
  f.sigma = std::sqrt(radial_variance(points, w, f.center, f.radius));
  return f;
}

Eigen::VectorXd sphere_residuals(const std::vector<Eigen::Matrix3Xd>& points, const Eigen::Vector3d& center,
                                 const Eigen::VectorXd& radius) {
  const Eigen::Index n = points.empty() ? 0 : points[0].cols();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n), count = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < points.size(); ++k)
    for (Eigen::Index i = 0; i < n; ++i)
      if (points[k].col(i).allFinite()) {
        const double e = (points[k].col(i) - center).norm() - radius(k);
        sum(i) += e * e;
        count(i) += 1;
      }
  Eigen::VectorXd r(n);
  for (Eigen::Index i = 0; i < n; ++i) r(i) = count(i) > 0 ? std::sqrt(sum(i) / count(i)) : kNaN;
  return r;
}

Eigen::Vector3d parent_point_in_child(const SegmentPoses& parent, const SegmentPoses& child,
                                      const Eigen::Vector3d& c_parent, const Eigen::VectorXd& w) {
  check_lengths(parent, child, w);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double wsum = 0;
  for (int i = 0; i < parent.frames(); ++i) {
    const double wi = weight_of(w, i);
    if (!(wi > 0) || !parent.valid[i] || !child.valid[i]) continue;
    sum += wi * child.R[i].transpose() * (parent.R[i] * c_parent + parent.t[i] - child.t[i]);
    wsum += wi;
  }
  if (!(wsum > 0)) throw NumericalError("joint centre: no frame has poses of both segments");
  return sum / wsum;
}

}  // namespace bodytwin::calib
