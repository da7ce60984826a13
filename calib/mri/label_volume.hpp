#pragma once
/// \file
/// A 3D label volume (a segmentation: one integer label per voxel) and its
/// placement in the scanner frame.
///
/// Frames and units: voxel (i, j, k) has its centre at
///   p = index_to_scanner · [i, j, k, 1]^T   [m, scanner frame]
/// (the NIfTI affine converted to metres; for NIfTI files the scanner frame is
/// NIfTI's world frame, nifti1.h: +x = Right, +y = Anterior, +z = Superior of
/// the subject). The columns of the 3×3 part are the voxel edge vectors, so a
/// voxel is the parallelepiped spanned by them around its centre (oblique and
/// sheared grids are exact). Label 0 is background.

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bodytwin::mri {

struct LabelVolume {
  std::array<int, 3> dim{{0, 0, 0}};  ///< voxel counts along i, j, k
  /// Homogeneous affine: voxel index -> voxel centre in the scanner frame [m].
  Eigen::Matrix4d index_to_scanner = Eigen::Matrix4d::Identity();
  std::vector<std::int32_t> labels;  ///< dim[0]·dim[1]·dim[2] labels, i fastest, then j, then k
  std::string source;                ///< file it came from (for messages)

  std::size_t size() const { return static_cast<std::size_t>(dim[0]) * dim[1] * dim[2]; }
  std::size_t index(int i, int j, int k) const { return (static_cast<std::size_t>(k) * dim[1] + j) * dim[0] + i; }
  /// Voxel edge vectors (columns) [m].
  Eigen::Matrix3d edges() const { return index_to_scanner.topLeftCorner<3, 3>(); }
  /// Edge lengths along i, j, k [m].
  Eigen::Vector3d spacing() const { return edges().colwise().norm().transpose(); }
  /// Volume of one voxel [m³] (|det| of the edge matrix).
  double voxel_volume() const;
  Eigen::Vector3d centre(int i, int j, int k) const {
    return index_to_scanner.topLeftCorner<3, 3>() * Eigen::Vector3d(i, j, k) + index_to_scanner.topRightCorner<3, 1>();
  }
  /// An empty volume of the given size, all background, with diagonal spacing [m].
  static LabelVolume zeros(int nx, int ny, int nz, const Eigen::Vector3d& spacing_m);
};

/// Per-label voxel counts (label -> count) for labels > 0, ascending labels.
std::vector<std::pair<std::int32_t, std::size_t>> label_counts(const LabelVolume& volume);

}  // namespace bodytwin::mri
