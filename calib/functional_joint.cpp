// Functional joint calibration: method dispatch, refinement and diagnostics.
#include "calib/functional_joint.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>

#include "calib/joint_axis.hpp"
#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::calib {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
// χ²(3 dof) 95 % quantile: the 95 % ellipsoid of a 3-D Gaussian.
constexpr double kChi2_3_95 = 7.814728;

std::string deg(double rad) { return format_fixed(rad * kRadToDeg, 1); }

// One closed-form estimate with frame weights w; used for the point estimate
// and inside the bootstrap.
struct Estimate {
  Eigen::Vector3d centre_parent, centre_child;
  Eigen::Vector3d axis_parent = Eigen::Vector3d::Zero(), axis_child = Eigen::Vector3d::Zero();
  Eigen::VectorXd radius;  // sphere only
};

Estimate closed_form(JointMethod m, const SegmentPoses& p, const SegmentPoses& c,
                     const std::vector<Eigen::Matrix3Xd>& pts, const Eigen::VectorXd& w, const SphereFitOptions& so) {
  Estimate e;
  if (m == JointMethod::Score) {
    const ScoreFit f = score_fit(p, c, w);
    e.centre_parent = f.centre_parent;
    e.centre_child = f.centre_child;
  } else if (m == JointMethod::Sphere) {
    const SphereFit f = sphere_fit(pts, w, so);
    e.centre_parent = f.center;
    e.centre_child = parent_point_in_child(p, c, f.center, w);
    e.radius = f.radius;
  } else {
    const SaraFit f = sara_fit(p, c, w);
    e.centre_parent = f.point_parent;
    e.centre_child = f.point_child;
    e.axis_parent = f.axis_parent;
    e.axis_child = f.axis_child;
  }
  return e;
}

double percentile95(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(0.95 * v.size())) - 1);
  return v[k];
}

ConfidenceRegion bootstrap(JointMethod m, const SegmentPoses& p, const SegmentPoses& c,
                           const std::vector<Eigen::Matrix3Xd>& pts, const Eigen::VectorXd& w_base, const Estimate& ref,
                           const FunctionalJointOptions& o) {
  ConfidenceRegion ci;
  std::vector<int> used;
  for (Eigen::Index i = 0; i < w_base.size(); ++i)
    if (w_base(i) > 0) used.push_back(static_cast<int>(i));
  const int n = static_cast<int>(used.size());
  const int L = std::min(std::max(o.bootstrap_block, 1), n);
  if (n == 0 || o.bootstrap_samples <= 0) return ci;
  std::mt19937_64 rng(o.seed);
  std::vector<Eigen::Vector3d> offsets;
  std::vector<double> dist, angle;
  for (int b = 0; b < o.bootstrap_samples; ++b) {
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(w_base.size());
    for (int drawn = 0; drawn < n; drawn += L) {
      const int start = static_cast<int>(rng() % static_cast<std::uint64_t>(n - L + 1));
      for (int j = 0; j < L; ++j) counts(used[start + j]) += 1.0;
    }
    Estimate e;
    try {
      e = closed_form(m, p, c, pts, counts.cwiseProduct(w_base), o.sphere_options);
    } catch (const NumericalError&) {
      continue;  // a degenerate resample; the region uses the others
    }
    Eigen::Vector3d d = e.centre_parent - ref.centre_parent;
    if (m == JointMethod::Sara) {
      // Where on the axis the point lies is a convention: measure across it.
      d -= ref.axis_parent * ref.axis_parent.dot(d);
      angle.push_back(std::acos(std::min(1.0, std::abs(e.axis_parent.dot(ref.axis_parent)))));
    }
    offsets.push_back(d);
    dist.push_back(d.norm());
  }
  ci.samples = static_cast<int>(offsets.size());
  if (ci.samples < 2) return ci;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& d : offsets) mean += d;
  mean /= ci.samples;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& d : offsets) cov += (d - mean) * (d - mean).transpose();
  cov /= ci.samples - 1;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  ci.semi_axes = (kChi2_3_95 * eig.eigenvalues().cwiseMax(0.0)).cwiseSqrt();
  ci.axes = eig.eigenvectors();
  ci.radius = percentile95(dist);
  ci.axis_angle = percentile95(angle);
  return ci;
}

double rms_finite(const Eigen::VectorXd& r, int& count) {
  double s = 0;
  count = 0;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (std::isfinite(r(i))) {
      s += r(i) * r(i);
      ++count;
    }
  return count ? std::sqrt(s / count) : 0.0;
}

}  // namespace

std::string FunctionalJointOptions::validate() const {
  if (bootstrap_samples < 0) return "bootstrap_samples must be >= 0";
  if (bootstrap_samples > kMaxBootstrapSamples)
    return "bootstrap_samples is " + std::to_string(bootstrap_samples) + "; at most " +
           std::to_string(kMaxBootstrapSamples) + " (200 gives the 95 % region to about 2 %)";
  if (bootstrap_block < 1) return "bootstrap_block must be >= 1";
  if (min_frames < 2) return "min_frames must be >= 2";
  if (!(min_conditioning >= 0)) return "min_conditioning must be >= 0";
  if (!(warn_range_of_motion >= 0)) return "warn_range_of_motion must be >= 0";
  if (refine) {
    if (std::string why = refine_options.validate(); !why.empty()) return why;
  }
  return {};
}

Eigen::Vector3d range_of_motion(const SegmentPoses& parent, const SegmentPoses& child) {
  std::vector<Eigen::Matrix3d> rel;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int i = 0; i < parent.frames() && i < child.frames(); ++i)
    if (parent.valid[i] && child.valid[i]) {
      rel.push_back(parent.R[i].transpose() * child.R[i]);
      sum += rel.back();
    }
  if (rel.empty()) return Eigen::Vector3d::Zero();
  // Chordal mean rotation: the rotation nearest to Σ R (SVD projection).
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d mean = svd.matrixU() * D * svd.matrixV().transpose();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& R : rel) {
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(R * mean.transpose()));
    const Eigen::Vector3d phi = aa.angle() * aa.axis();
    lo = lo.cwiseMin(phi);
    hi = hi.cwiseMax(phi);
  }
  return hi - lo;
}

FunctionalJointSummary estimate_functional_joint(const SegmentPoses& parent, const SegmentPoses& child,
                                                 const std::vector<MarkerTrajectory>& child_markers,
                                                 const FunctionalJointOptions& o) {
  if (const std::string why = o.validate(); !why.empty()) throw InputError("joint calibration options: " + why);
  if (parent.frames() != child.frames()) throw InputError("joint centre: parent and child have different frame counts");
  FunctionalJointSummary r;
  r.method = o.method;
  r.frames = parent.frames();
  r.parent_skipped = parent.skipped;
  r.child_skipped = child.skipped;
  int count = 0;
  r.parent_fit_rms = rms_finite(parent.residual, count);
  r.child_fit_rms = rms_finite(child.residual, count);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(r.frames);
  for (int i = 0; i < r.frames; ++i) w(i) = parent.valid[i] && child.valid[i] ? 1.0 : 0.0;
  r.frames_used = static_cast<int>(w.sum());
  if (r.frames_used < o.min_frames)
    throw InputError("joint centre: only " + std::to_string(r.frames_used) + " of " + std::to_string(r.frames) +
                     " frames have poses of both segments (parent " + std::to_string(parent.skipped) + ", child " +
                     std::to_string(child.skipped) + " frames with fewer than 3 visible markers); need " +
                     std::to_string(o.min_frames) + ": check the marker names and gaps");

  // Conditioning and range of motion before estimating: refuse what cannot be trusted.
  r.singular_values = pose_system_singular_values(accumulate_pose_system(parent, child, w));
  r.range_of_motion = range_of_motion(parent, child);
  const bool axis = o.method == JointMethod::Sara;
  r.conditioning = axis ? r.singular_values(1) : r.singular_values(0);
  Eigen::Vector3d rom = r.range_of_motion;
  std::sort(rom.data(), rom.data() + 3);
  const std::string rom_text = "range of motion about parent x/y/z " + deg(r.range_of_motion.x()) + "/" +
                               deg(r.range_of_motion.y()) + "/" + deg(r.range_of_motion.z()) + " deg";
  if (r.conditioning < o.min_conditioning) {
    std::ostringstream s;
    s << to_string(o.method) << ": motion is singular or too small (conditioning " << std::setprecision(3)
      << r.conditioning << " < " << o.min_conditioning << ", " << rom_text << "); "
      << (axis ? "record a larger flexion movement"
               : "record a larger movement in at least two planes (a single-plane movement defines an axis: use "
                 "--method sara)");
    throw NumericalError(s.str());
  }
  if (!axis && rom(1) < o.warn_range_of_motion)
    r.warnings.push_back("insufficient motion for a centre: " + rom_text + "; fewer than two planes reach " +
                         deg(o.warn_range_of_motion) + " deg, the centre may be off by several mm");
  if (axis && rom(2) < o.warn_range_of_motion)
    r.warnings.push_back("insufficient motion for an axis: " + rom_text + "; no plane reaches " +
                         deg(o.warn_range_of_motion) + " deg");

  const std::vector<Eigen::Matrix3Xd> pts = o.method == JointMethod::Sphere
                                                ? markers_in_parent_frame(parent, child_markers)
                                                : std::vector<Eigen::Matrix3Xd>{};
  Estimate e = closed_form(o.method, parent, child, pts, w, o.sphere_options);
  Eigen::VectorXd w_robust = w;
  if (o.refine) {
    if (o.method == JointMethod::Score) {
      r.refinement = refine_score(parent, child, e.centre_parent, e.centre_child, o.refine_options);
    } else if (o.method == JointMethod::Sphere) {
      r.refinement = refine_sphere(pts, e.centre_parent, e.radius, o.refine_options);
    } else {
      SaraFit f;
      f.point_parent = e.centre_parent;
      f.point_child = e.centre_child;
      f.axis_parent = e.axis_parent;
      f.axis_child = e.axis_child;
      r.refinement = refine_sara(parent, child, f, o.refine_options);
      e.centre_parent = f.point_parent;
      e.centre_child = f.point_child;
      e.axis_parent = f.axis_parent;
      e.axis_child = f.axis_child;
    }
    r.refined = true;
    if (!r.refinement.usable())
      r.warnings.push_back("robust refinement failed (" + r.refinement.message +
                           "); the closed-form estimate is reported");
    else
      w_robust = r.refinement.weights.cwiseProduct(w);
    // The Ceres model has no noise-bias term: a last weighted closed-form step
    // with the robust weights adds it (an IRLS step at the robust optimum).
    if (o.method == JointMethod::Score && r.refinement.usable())
      e = closed_form(o.method, parent, child, pts, w_robust, o.sphere_options);
  }
  if (o.method == JointMethod::Sphere) e.centre_child = parent_point_in_child(parent, child, e.centre_parent, w_robust);

  r.centre_parent = e.centre_parent;
  r.centre_child = e.centre_child;
  r.has_axis = axis;
  r.axis_parent = e.axis_parent;
  r.axis_child = e.axis_child;
  if (o.method == JointMethod::Sphere) {
    r.residual = sphere_residuals(pts, e.centre_parent, e.radius);
  } else if (axis) {
    SaraFit f;
    f.point_parent = e.centre_parent;
    f.point_child = e.centre_child;
    f.axis_parent = e.axis_parent;
    f.axis_child = e.axis_child;
    r.residual = sara_residuals(parent, child, f);
  } else {
    r.residual = score_residuals(parent, child, e.centre_parent, e.centre_child);
  }
  for (int i = 0; i < r.frames; ++i)
    if (!(w(i) > 0)) r.residual(i) = std::numeric_limits<double>::quiet_NaN();
  r.rms_residual = rms_finite(r.residual, count);
  Eigen::Vector3d lab = Eigen::Vector3d::Zero(), axis_lab = Eigen::Vector3d::Zero();
  for (int i = 0; i < r.frames; ++i) {
    if (!(w(i) > 0)) continue;
    lab += 0.5 * (parent.R[i] * e.centre_parent + parent.t[i] + child.R[i] * e.centre_child + child.t[i]);
    axis_lab += 0.5 * (parent.R[i] * e.axis_parent + child.R[i] * e.axis_child);
  }
  r.centre_lab = lab / r.frames_used;
  if (axis) r.axis_lab = axis_lab.normalized();

  // The region is centred on the closed form with the final weights, which the
  // resamples reproduce without their own refinement.
  const Estimate ref = closed_form(o.method, parent, child, pts, w_robust, o.sphere_options);
  r.ci95 = bootstrap(o.method, parent, child, pts, w_robust, ref, o);
  return r;
}

}  // namespace bodytwin::calib
