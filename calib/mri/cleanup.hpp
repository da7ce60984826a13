#pragma once
/// \file
/// Slice-wise clean-up of a label volume with OpenCV: small in-slice islands of
/// a label are removed (set to background) and small enclosed background holes
/// inside a label are filled. Slices are the planes k = const of the volume
/// (the acquisition planes of NIfTI volumes from axial scans).

#include <cstdint>
#include <string>
#include <vector>

#include "calib/mri/label_volume.hpp"

namespace bodytwin::mri {

struct CleanupOptions {
  /// In-slice 8-connected components of a label with an area below this are
  /// removed [m²]; default 4 mm² (a few voxels of a 1 mm scan, below one voxel
  /// of a 3 mm scan, so coarse scans keep every voxel). 0 disables.
  double min_island_area = 4e-6;
  /// Keep a small island when the same label continues in the slice above or
  /// below it (a thin bone tip is a small cross-section of a real 3D structure).
  bool keep_islands_continuing_across_slices = true;
  /// 4-connected background regions completely enclosed by one label with an
  /// area up to this are filled with that label [m²]; default 1 cm². Regions
  /// holding another label are never touched. 0 disables.
  double max_hole_area = 1e-4;
  /// Empty if valid, else a message naming the field.
  std::string validate() const;
};

/// What clean-up changed for one label.
struct LabelCleanup {
  std::int32_t label = 0;
  std::size_t islands_removed = 0, voxels_removed = 0;
  std::size_t holes_filled = 0, voxels_filled = 0;
};

struct CleanupReport {
  std::vector<LabelCleanup> labels;  ///< one entry per processed label, ascending
  std::size_t voxels_removed() const;
  std::size_t voxels_filled() const;
};

/// Cleans the given labels of `volume` in place (all labels > 0 present when
/// `labels` is empty). Throws InputError if the options are invalid.
CleanupReport clean_labels(LabelVolume& volume, const CleanupOptions& options, std::vector<std::int32_t> labels = {});

}  // namespace bodytwin::mri
