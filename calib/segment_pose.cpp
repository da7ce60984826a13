// Segment poses from skin markers: reference geometry and per-frame rigid fits.
#include "calib/segment_pose.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace bodytwin::calib {
namespace {

std::string marker_label(const std::vector<std::string>& names, size_t k) {
  return k < names.size() ? "'" + names[k] + "'" : "#" + std::to_string(k + 1);
}

bool visible(const MarkerTrajectory& m, Eigen::Index i) { return m.row(i).allFinite(); }

// Second singular value of the centred columns: ~0 when the points lie on a line.
// Taken as the square root of the middle eigenvalue of the 3x3 scatter matrix
// c·cᵀ (the same number; a dynamic-size SVD compiles far slower).
double spread(const Eigen::Matrix3Xd& p) {
  if (p.cols() < 3) return 0.0;
  const Eigen::Matrix3Xd c = p.colwise() - p.rowwise().mean();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c * c.transpose(), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(eig.eigenvalues()(1), 0.0));  // eigenvalues ascending
}

SegmentGeometry make_geometry(const Eigen::Matrix3Xd& lab, const std::vector<std::string>& names,
                              const std::string& what) {
  if (lab.cols() < 3)
    throw InputError(what + ": a segment needs at least 3 markers, got " + std::to_string(lab.cols()));
  if (spread(lab) < 1e-3)
    throw InputError(what + ": the segment's markers are (nearly) collinear; use markers that span a plane");
  SegmentGeometry g;
  g.origin_lab = lab.rowwise().mean();
  g.local = lab.colwise() - g.origin_lab;
  g.marker_names = names;
  return g;
}

}  // namespace

std::string PoseFitOptions::validate() const {
  if (min_markers < 3) return "min_markers must be at least 3 (a rigid pose needs 3 non-collinear markers)";
  if (!(min_spread >= 0)) return "min_spread must be >= 0";
  return {};
}

SegmentGeometry geometry_from_static(const std::vector<MarkerTrajectory>& markers,
                                     const std::vector<std::string>& names, const std::string& what) {
  Eigen::Matrix3Xd lab(3, markers.size());
  for (size_t k = 0; k < markers.size(); ++k) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (Eigen::Index i = 0; i < markers[k].rows(); ++i)
      if (visible(markers[k], i)) {
        sum += markers[k].row(i).transpose();
        ++n;
      }
    if (n == 0) throw InputError(what + ": marker " + marker_label(names, k) + " is never visible; check the name");
    lab.col(k) = sum / n;
  }
  return make_geometry(lab, names, what);
}

SegmentGeometry geometry_from_first_frame(const std::vector<MarkerTrajectory>& markers,
                                          const std::vector<std::string>& names, const std::string& what) {
  if (markers.empty()) throw InputError(what + ": no markers given for the segment");
  const Eigen::Index n = markers[0].rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    bool all = true;
    for (const auto& m : markers) all = all && i < m.rows() && visible(m, i);
    if (!all) continue;
    Eigen::Matrix3Xd lab(3, markers.size());
    for (size_t k = 0; k < markers.size(); ++k) lab.col(k) = markers[k].row(i).transpose();
    return make_geometry(lab, names, what);
  }
  throw InputError(what + ": no frame shows all the segment's markers at once; give a static trial (--static FILE)");
}

double rigid_fit(const Eigen::Matrix3Xd& p, const Eigen::Matrix3Xd& q, const Eigen::VectorXd& w, Eigen::Matrix3d& R,
                 Eigen::Vector3d& t) {
  const double wsum = w.sum();
  const Eigen::Vector3d pc = p * w / wsum, qc = q * w / wsum;
  // Cross-covariance H = Σ w (p − p̄)(q − q̄)^T; R = V·diag(1, 1, det(V U^T))·U^T.
  const Eigen::Matrix3d H = (p.colwise() - pc) * w.asDiagonal() * (q.colwise() - qc).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  R = svd.matrixV() * D * svd.matrixU().transpose();
  t = qc - R * pc;
  const Eigen::VectorXd e2 = ((R * p).colwise() + t - q).colwise().squaredNorm().transpose();
  return std::sqrt(e2.dot(w) / wsum);
}

SegmentPoses fit_segment_poses(const std::vector<MarkerTrajectory>& markers, const SegmentGeometry& geometry,
                               const PoseFitOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) throw InputError("pose fit options: " + why);
  const auto K = static_cast<Eigen::Index>(markers.size());
  if (K != geometry.local.cols())
    throw InputError("segment pose fit: " + std::to_string(K) + " marker trajectories for a geometry of " +
                     std::to_string(geometry.local.cols()) + " markers");
  const Eigen::Index n = K ? markers[0].rows() : 0;
  for (const auto& m : markers)
    if (m.rows() != n) throw InputError("segment pose fit: marker trajectories differ in length");

  SegmentPoses out;
  out.geometry = geometry;
  out.R.assign(n, Eigen::Matrix3d::Identity());
  out.t.assign(n, Eigen::Vector3d::Zero());
  out.valid.assign(n, 0);
  out.residual = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::quiet_NaN());
  out.markers_used.assign(n, 0);
  Eigen::Matrix3Xd q(3, K);
  Eigen::VectorXd w(K);
  for (Eigen::Index i = 0; i < n; ++i) {
    int seen = 0;
    for (Eigen::Index k = 0; k < K; ++k) {
      const bool v = visible(markers[k], i);
      w(k) = v ? 1.0 : 0.0;
      q.col(k) = v ? Eigen::Vector3d(markers[k].row(i).transpose()) : Eigen::Vector3d::Zero();
      seen += v;
    }
    if (seen < options.min_markers) {
      ++out.skipped;
      continue;
    }
    if (seen < K) {
      Eigen::Matrix3Xd sub(3, seen);
      for (Eigen::Index k = 0, j = 0; k < K; ++k)
        if (w(k) > 0) sub.col(j++) = geometry.local.col(k);
      if (spread(sub) < options.min_spread) {
        ++out.skipped;
        continue;
      }
    }
    out.residual(i) = rigid_fit(geometry.local, q, w, out.R[i], out.t[i]);
    out.valid[i] = 1;
    out.markers_used[i] = seen;
  }
  return out;
}

double marker_noise_variance(const SegmentPoses& poses) {
  double sum = 0, dof = 0;
  for (int i = 0; i < poses.frames(); ++i) {
    if (!poses.valid[i]) continue;
    const int k = poses.markers_used[i];
    sum += k * poses.residual(i) * poses.residual(i);
    dof += 3.0 * k - 6.0;
  }
  return dof > 0 ? sum / dof : 0.0;
}

Eigen::Matrix3d rotation_noise_covariance(const SegmentGeometry& geometry, double sigma2) {
  const Eigen::Matrix3Xd p = geometry.local.colwise() - geometry.local.rowwise().mean();
  const Eigen::Matrix3d J = p.colwise().squaredNorm().sum() * Eigen::Matrix3d::Identity() - p * p.transpose();
  return sigma2 * J.inverse();
}

}  // namespace bodytwin::calib
