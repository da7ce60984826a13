// Analytic phantoms: the voxel mass properties must converge to the closed-form
// values (0.5 % at 1 mm voxels, 2 % at 3 mm) and the axes must line up.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "calib/mri/voxel_inertia.hpp"
#include "tests/calib/mri_phantom.hpp"

namespace bodytwin::mri {
namespace {

using test::Phantom;

constexpr double kMuscle = 1050, kBone = 1920;

std::vector<std::uint32_t> labelled(const LabelVolume& v) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v.labels[i] > 0) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / M_PI;
}

// Checks mass, COM, principal moments against the truth and, for every axis
// whose moment is distinct from the others, its direction.
void check(const Phantom& ph, double h, double tol, const char* what) {
  SCOPED_TRACE(std::string(what) + " at " + std::to_string(h * 1e3) + " mm");
  const LabelVolume vol = test::voxelize(ph, h);
  const LabelDensities rho({{1, kMuscle}, {2, kBone}});
  const InertialProperties p = voxel_inertia(vol, labelled(vol), rho);
  const Eigen::Matrix3d& R = test::phantom_rotation();

  EXPECT_NEAR(p.mass, ph.truth.mass, tol * ph.truth.mass);
  const Eigen::Vector3d com = test::phantom_offset() + R * ph.truth.com;
  EXPECT_LT((p.com - com).norm(), tol * 2 * ph.half_extent.maxCoeff())
      << p.com.transpose() << " vs " << com.transpose();

  const Eigen::Matrix3d I = R * ph.truth.inertia * R.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  double worst_moment = 0, worst_axis = 0;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(p.principal_moments[a], eig.eigenvalues()[a], tol * eig.eigenvalues()[a]) << "moment " << a;
    worst_moment = std::max(worst_moment, std::abs(p.principal_moments[a] / eig.eigenvalues()[a] - 1));
  }
  for (int a = 0; a < 3; ++a) {
    bool distinct = true;
    for (int b = 0; b < 3; ++b) {
      if (b != a && std::abs(eig.eigenvalues()[a] - eig.eigenvalues()[b]) < 0.05 * eig.eigenvalues()[a])
        distinct = false;
    }
    if (!distinct) continue;
    const double deg = angle_deg(p.principal_axes.col(a), eig.eigenvectors().col(a));
    EXPECT_LT(deg, 1.0) << "axis " << a;
    worst_axis = std::max(worst_axis, deg);
  }
  std::fprintf(stderr, "%-16s %.0f mm: mass %+.3f %%, COM %.3f mm, worst moment %.3f %%, worst axis %.3f deg\n", what,
               h * 1e3, 100 * (p.mass / ph.truth.mass - 1), 1e3 * (p.com - com).norm(), 100 * worst_moment, worst_axis);
  // The principal frame is a right-handed rotation diagonalising the tensor.
  EXPECT_NEAR(p.principal_axes.determinant(), 1.0, 1e-12);
  const Eigen::Matrix3d D = p.principal_axes.transpose() * p.inertia_com * p.principal_axes;
  EXPECT_LT((D - Eigen::Matrix3d(p.principal_moments.asDiagonal())).norm(), 1e-9 * p.principal_moments.norm());
}

TEST(MriPhantom, SolidCylinder) {
  const Phantom ph = test::solid_cylinder(0.04, 0.20, kMuscle);
  check(ph, 1e-3, 0.005, "solid cylinder");
  check(ph, 3e-3, 0.02, "solid cylinder");
}

TEST(MriPhantom, HollowCylinder) {
  const Phantom ph = test::hollow_cylinder(0.04, 0.028, 0.20, kMuscle);
  check(ph, 1e-3, 0.005, "hollow cylinder");
  check(ph, 3e-3, 0.02, "hollow cylinder");
}

TEST(MriPhantom, Ellipsoid) {
  const Phantom ph = test::ellipsoid(0.05, 0.035, 0.09, kMuscle);
  check(ph, 1e-3, 0.005, "ellipsoid");
  check(ph, 3e-3, 0.02, "ellipsoid");
}

TEST(MriPhantom, TwoTissueFrustum) {
  const Phantom ph = test::two_tissue_frustum(0.05, 0.035, 0.25, 0.01, kMuscle, kBone);
  // The bone core makes the distal end relatively heavier than muscle alone would.
  EXPECT_GT(ph.truth.mass, kMuscle * M_PI * 0.25 * (0.05 * 0.05 + 0.05 * 0.035 + 0.035 * 0.035) / 3);
  check(ph, 1e-3, 0.005, "frustum");
  check(ph, 3e-3, 0.02, "frustum");
}

// Each voxel's own box inertia is included: one voxel is one box.
TEST(MriPhantom, SingleVoxelIsABox) {
  LabelVolume v = LabelVolume::zeros(3, 3, 3, Eigen::Vector3d(0.002, 0.003, 0.005));
  v.labels[v.index(1, 1, 1)] = 1;
  const InertialProperties p = voxel_inertia(v, labelled(v), LabelDensities({{1, 1000.0}}));
  const double m = 1000 * 0.002 * 0.003 * 0.005;
  EXPECT_DOUBLE_EQ(p.mass, m);
  EXPECT_NEAR((p.com - Eigen::Vector3d(0.002, 0.003, 0.005)).norm(), 0, 1e-15);
  const Eigen::Vector3d box(m / 12 * (9e-6 + 25e-6), m / 12 * (4e-6 + 25e-6), m / 12 * (4e-6 + 9e-6));
  EXPECT_NEAR((p.inertia_com.diagonal() - box).norm(), 0, 1e-6 * box.norm());
  EXPECT_NEAR(p.inertia_com(0, 1), 0, 1e-20);
  // Background and labels without a density carry no mass.
  EXPECT_DOUBLE_EQ(voxel_inertia(v, {0u}, LabelDensities({{1, 1000.0}})).mass, 0.0);
  EXPECT_EQ(voxel_inertia(v, {}, LabelDensities()).voxel_count, 0u);
}

}  // namespace
}  // namespace bodytwin::mri
