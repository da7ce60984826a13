#pragma once
/// \file
/// Label volumes from stacks of 2D label images (PNG, TIFF, anything OpenCV's
/// imgcodecs decodes losslessly), one image per slice, or one multi-page TIFF.
///
/// Placement: pixel (column c, row r) of slice s is voxel (i, j, k) = (c, r, k)
/// with k = s (ascending) or n-1-s (descending); the affine is
/// diag(spacing) with voxel (0, 0, 0) at the scanner origin. Pixels must be
/// single-channel integers (8/16/32 bit) or whole-number floats.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calib/mri/label_volume.hpp"

namespace bodytwin::mri {

enum class SliceOrder {
  Ascending,  ///< the first image is slice k = 0
  Descending  ///< the first image is the last slice
};

/// Reads the images (or the pages of a single multi-page TIFF) into a volume
/// with voxel spacing `spacing` [m] along (column, row, slice). Throws
/// ParseError naming the image for undecodable files, colour images,
/// non-integral pixels and slices whose size differs from the first.
LabelVolume read_label_stack(const std::vector<std::string>& files, const Eigen::Vector3d& spacing, SliceOrder order);

/// The *.png, *.tif and *.tiff files of `directory`, sorted by name (use
/// zero-padded slice numbers). Throws InputError if there are none.
std::vector<std::string> list_label_images(const std::string& directory);

/// Writes slice k of `volume` as a 16-bit PNG or TIFF (by extension) at `path`;
/// labels must be in 0..65535.
void write_label_slice(const LabelVolume& volume, int k, const std::string& path);

}  // namespace bodytwin::mri
