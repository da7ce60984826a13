#pragma once
/// \file
/// Exact rigid-body properties of a set of voxels, principal axes, and the
/// least-squares rigid registration of a segment to a model frame.
///
/// Each voxel is a homogeneous parallelepiped (edges = columns E of the volume
/// affine, density ρ of its tissue, mass m_v = ρ·|det E|). The segment's
/// second moment about its centre of mass c is
///   J = Σ m_v (p_v - c)(p_v - c)^T + (Σ m_v / 12)·E·E^T,
/// the first term the voxel centres as point masses, the second each voxel's own
/// box (the covariance of a uniform box is E·E^T/12). The inertia tensor about c
/// is I = tr(J)·1 - J. Both terms are exact for the voxelised body, also on
/// oblique or sheared grids. Units: kg, m, kg·m²; frame: scanner.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "calib/mri/label_volume.hpp"

namespace bodytwin::mri {

/// Density per label [kg/m³], 0 for labels without one (background). Dense
/// lookup for the usual small label numbers.
class LabelDensities {
 public:
  LabelDensities() = default;
  explicit LabelDensities(const std::map<std::int32_t, double>& density_of_label);
  double operator()(std::int32_t label) const {
    if (label >= 0 && static_cast<std::size_t>(label) < dense_.size()) return dense_[label];
    const auto it = sparse_.find(label);
    return it == sparse_.end() ? 0.0 : it->second;
  }

 private:
  std::vector<double> dense_;
  std::map<std::int32_t, double> sparse_;
};

struct InertialProperties {
  std::size_t voxel_count = 0;
  double volume = 0;                                            ///< [m³]
  double mass = 0;                                              ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();                ///< centre of mass [m]
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();        ///< inertia about the COM [kg·m²]
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  ///< eigenvalues of inertia_com, ascending [kg·m²]
  /// Unit principal axes as columns (column k belongs to principal_moments[k]),
  /// a right-handed rotation; columns 0 and 1 have a positive largest component.
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();
};

/// Mass properties of `voxels` (linear indices into `volume`), masses from
/// the labels' densities. An empty set gives all zeros (mass 0).
InertialProperties voxel_inertia(const LabelVolume& volume, const std::vector<std::uint32_t>& voxels,
                                 const LabelDensities& density);

/// Principal moments (ascending) and axes of a symmetric inertia tensor, with
/// the axis convention of InertialProperties.
void principal_decomposition(const Eigen::Matrix3d& inertia, Eigen::Vector3d& moments, Eigen::Matrix3d& axes);

/// A rigid map p_model = R·p_scanner + t fitted to point pairs.
struct RigidFit {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double rms_residual = 0;  ///< root-mean-square of |R·s_i + t - m_i| [m]
  double max_residual = 0;  ///< largest |R·s_i + t - m_i| [m]
  int points = 0;
};

/// Least-squares rigid fit (rotation + translation, no scale) of `scanner`
/// points onto `model` points: the SVD solution of Arun, Huang & Blostein
/// (1987), IEEE PAMI 9:698, with Umeyama's (1991) reflection correction.
/// Needs >= 3 pairs not all on one line; throws InputError otherwise.
RigidFit fit_rigid(const std::vector<Eigen::Vector3d>& scanner, const std::vector<Eigen::Vector3d>& model);

/// `p` expressed in the frame reached by `fit`: com -> R·com + t, inertia ->
/// R·I·R^T; moments unchanged, axes = R·axes up to the sign convention above.
InertialProperties transformed(const InertialProperties& p, const RigidFit& fit);

}  // namespace bodytwin::mri
