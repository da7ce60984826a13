// SARA: the hinge axis from the null space of the stacked pose system.
#include "calib/joint_axis.hpp"

#include <Eigen/Eigenvalues>
#include <limits>

#include "core/error.hpp"

namespace bodytwin::calib {

SaraFit sara_fit(const PoseSystem& s) {
  if (s.frames < 2 || !(s.weight > 0))
    throw NumericalError("SARA: fewer than 2 frames with poses of both segments; check the markers' visibility");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(s.normal / s.weight);
  const Eigen::Matrix<double, 6, 1> lambda = eig.eigenvalues();
  if (!(lambda(1) > 1e-14 * lambda(5)))
    throw NumericalError(
        "SARA: the stacked pose system has a null space of dimension >= 2 (no rotation); record a flexion movement");
  SaraFit f;
  const Eigen::Matrix<double, 6, 1> n = eig.eigenvectors().col(0);
  f.axis_parent = n.head<3>().normalized();
  f.axis_child = n.tail<3>().normalized();
  Eigen::Index k;
  f.axis_parent.cwiseAbs().maxCoeff(&k);
  if (f.axis_parent(k) < 0) {
    f.axis_parent = -f.axis_parent;
    f.axis_child = -f.axis_child;
  }
  // Minimum-norm solution: the pseudo-inverse restricted to the 5 excited directions.
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  const Eigen::Matrix<double, 6, 1> g = s.rhs / s.weight;
  for (int j = 1; j < 6; ++j) x += eig.eigenvectors().col(j) * (eig.eigenvectors().col(j).dot(g) / lambda(j));
  f.point_parent = x.head<3>();
  f.point_child = x.tail<3>();
  f.singular_values = lambda.cwiseMax(0.0).cwiseSqrt();
  return f;
}

SaraFit sara_fit(const SegmentPoses& parent, const SegmentPoses& child, const Eigen::VectorXd& w) {
  return sara_fit(accumulate_pose_system(parent, child, w));
}

Eigen::VectorXd sara_residuals(const SegmentPoses& parent, const SegmentPoses& child, const SaraFit& fit) {
  Eigen::VectorXd r = Eigen::VectorXd::Constant(parent.frames(), std::numeric_limits<double>::quiet_NaN());
  for (int i = 0; i < parent.frames() && i < child.frames(); ++i) {
    if (!parent.valid[i] || !child.valid[i]) continue;
    const Eigen::Vector3d a = (parent.R[i] * fit.axis_parent + child.R[i] * fit.axis_child).normalized();
    const Eigen::Vector3d d = parent.R[i] * fit.point_parent + parent.t[i] - child.R[i] * fit.point_child - child.t[i];
    r(i) = (d - a * a.dot(d)).norm();
  }
  return r;
}

}  // namespace bodytwin::calib
