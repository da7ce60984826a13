#pragma once
/// \file
/// Per-segment point clouds of a label volume: the voxels of every mapped
/// label grouped by segment (voxel centres carrying the voxel's mass), optional
/// cutting planes, statistical outlier removal and a cross-check of the
/// principal axes with PCL. PCL itself stays inside segment_clouds.cpp, where
/// a segment becomes a pcl::PointCloud<PointXYZI> (voxel centres, intensity =
/// voxel mass in kg); elsewhere clouds are voxel index lists into the volume.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "calib/mri/label_map.hpp"
#include "calib/mri/label_volume.hpp"
#include "calib/mri/voxel_inertia.hpp"

namespace bodytwin::mri {

struct CloudOptions {
  /// Remove statistical outliers (PCL StatisticalOutlierRemoval): a voxel whose
  /// mean distance to its `outlier_neighbours` nearest voxels exceeds the mean
  /// over the cloud by more than `outlier_stddev` standard deviations. Only
  /// surface voxels are tested (a voxel whose 6 face neighbours all belong to
  /// the same segment has the smallest possible neighbour distances and can
  /// never be an outlier), which keeps the k-d tree small.
  bool remove_outliers = true;
  int outlier_neighbours = 8;
  /// Voxel neighbour distances are quantised (1, √2, √3 voxels), so their spread is
  /// narrow and 3σ already cuts thin but real edges: on the TotalSegmentator hip
  /// bone 3σ removed 28 of 13914 voxels, 5σ only the one isolated voxel.
  double outlier_stddev = 5.0;
  /// Compare the principal axes with PCL's MomentOfInertiaEstimation on (at
  /// most `cross_check_max_points`, evenly subsampled) voxel centres.
  bool pcl_cross_check = true;
  std::size_t cross_check_max_points = 50000;
  /// Empty if valid, else a message naming the field.
  std::string validate() const;
};

/// One segment's voxels.
struct SegmentCloud {
  std::string name;
  std::vector<std::int32_t> labels;   ///< the labels it was built from
  std::vector<std::uint32_t> voxels;  ///< linear voxel indices into the volume
  std::size_t outliers_removed = 0;
};

/// Groups the voxels of the map's labels by segment (segments in order of
/// their first label), then applies the map's cuts in order. Throws InputError
/// for a volume without any mapped voxel, a segment whose labels are all empty
/// ("empty label"), and a cut that leaves one side empty; a single empty label
/// of a segment with other voxels is a warning.
std::vector<SegmentCloud> segment_clouds(const LabelVolume& volume, const LabelMap& map,
                                         std::vector<std::string>* warnings = nullptr);

/// Statistical outlier removal on `cloud` (see CloudOptions); returns the
/// number of voxels removed (also added to cloud.outliers_removed). `map`
/// decides which neighbours count as the same segment.
std::size_t remove_outliers(const LabelVolume& volume, const LabelMap& map, SegmentCloud& cloud,
                            const CloudOptions& options);

/// PCL's view of a segment's cloud. MomentOfInertiaEstimation weighs every
/// point equally (it ignores the mass carried in the intensity), so it matches
/// the voxel result exactly only for one tissue on a cubic grid.
struct PclCrossCheck {
  bool done = false;
  std::size_t points = 0;                              ///< points PCL was given
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< [m, scanner]
  /// PCL major, middle, minor axes (largest to smallest spread) as columns; the
  /// major axis corresponds to the smallest principal moment of inertia.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  /// Angle between each PCL axis and the matching voxel principal axis [deg];
  /// NaN where the voxel moments are within 1 % of each other (axis not unique).
  Eigen::Vector3d axis_deviation_deg = Eigen::Vector3d::Zero();
  double centroid_distance = 0;  ///< |PCL centroid - voxel COM| [m]
};

PclCrossCheck pcl_cross_check(const LabelVolume& volume, const std::vector<std::uint32_t>& voxels,
                              const LabelDensities& density, const InertialProperties& voxel_result,
                              const CloudOptions& options);

}  // namespace bodytwin::mri
