#pragma once
/// \file
/// Missing marker samples: a per-marker gap report and gap filling.
///
/// Filling, in order:
/// 1. Rigid-cluster fill: for a marker listed in a segment cluster (markers
///    assumed rigidly attached to one segment), at each missing frame where
///    at least 3 other markers of the cluster are visible, the marker's
///    position is carried from the nearest frame (in time) where it and those
///    same markers were all visible, by the least-squares rigid motion of
///    those markers between the two frames (Kabsch / Arun et al. 1987, SVD).
/// 2. Cubic-spline fill: an interior gap of at most `max_gap` frames is
///    bridged per coordinate by a natural cubic spline through up to
///    `support` visible frames on each side. Gaps touching the first or last
///    frame are never extrapolated.

#include <string>
#include <vector>

#include "calib/recording.hpp"

namespace bodytwin::calib {

/// Frames [first, first + length) of one marker are missing.
struct Gap {
  Eigen::Index first = 0;
  Eigen::Index length = 0;
};

/// Maximal runs of missing frames of `m`, in frame order.
std::vector<Gap> find_gaps(const Marker& m);

struct MarkerGapReport {
  std::string marker;
  Eigen::Index missing = 0;  ///< missing frames
  Eigen::Index longest = 0;  ///< longest gap, frames
  std::vector<Gap> gaps;
};

struct GapReport {
  Eigen::Index frames = 0;
  Eigen::Index missing_samples = 0;      ///< (marker, frame) pairs missing
  std::vector<MarkerGapReport> markers;  ///< one per marker, recording order
};

GapReport gap_report(const Recording& rec);

struct GapFillOptions {
  /// Longest gap (frames) the cubic spline bridges. Default 10 frames: the C3D
  /// header's customary "maximum interpolation gap". 0 disables spline filling.
  Eigen::Index max_gap = 10;
  /// Visible frames used on each side of a gap for the spline. Default 8.
  Eigen::Index support = 8;
  /// Rigid clusters: each a list of marker names on one segment (>= 4 names for any effect:
  /// the filled marker plus 3 visible ones). Names absent from the recording are ignored.
  std::vector<std::vector<std::string>> clusters;
  /// Longest gap (frames) rigid-cluster fill bridges; 0 = any length. Default 0.
  Eigen::Index max_rigid_gap = 0;
  std::string validate() const;
};

struct GapFillSummary {
  Eigen::Index filled_rigid = 0;   ///< samples filled from clusters
  Eigen::Index filled_spline = 0;  ///< samples filled by splines
  Eigen::Index still_missing = 0;  ///< samples missing afterwards
  std::string brief() const;
};

/// Fills gaps of rec's markers in place (residuals of filled samples become 0,
/// the C3D code for "interpolated"). Throws InputError for invalid options.
GapFillSummary fill_gaps(Recording& rec, const GapFillOptions& options);

}  // namespace bodytwin::calib
