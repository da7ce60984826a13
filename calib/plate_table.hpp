#pragma once
/// \file
/// Force plates from a text table, for labs that export the plates' outputs
/// rather than a C3D with a FORCE_PLATFORM group. One row per sample, comma
/// separated, no header; lines starting with '#' are comments:
///
///     time, F1x, F1y, F1z, C1x, C1y, C1z, F2x, F2y, F2z, C2x, C2y, C2z, ...
///
/// - time [s], uniformly spaced and increasing;
/// - per plate k: the force on the subject [N] and the centre of pressure
///   [m], lab frame (z up), so that a person standing on a plate reads
///   Fz ≈ +body weight. This is the layout of the lifting study of Millard,
///   Sreenivasa & Mombaur 2017 (Front Robot AI 4:41), files
///   `stoopK_F1Cop1F2Cop2_2D.csv` (data/lifting2017/mocap/PROVENANCE.md).
/// - The free moment is not in the table: it is taken as 0. In a sagittal
///   analysis it would act about the vertical and drops out.
/// - A plate whose vertical force is at or below `cop_threshold` [N] has no
///   centre of pressure (NaN), as ForcePlate documents: an unloaded plate's
///   COP is noise.
///
/// The table becomes a Recording with force plates sampled at the table's
/// rate (Recording::analog_rate = point_rate, time = the time column) and no
/// markers.

#include <string>
#include <string_view>
#include <vector>

#include "calib/recording.hpp"

namespace bodytwin::calib {

/// A comma-separated table of numbers without a header: rows of equal
/// length, '#' comment lines and blank lines skipped.
struct NumberTable {
  std::string source;
  std::vector<std::vector<double>> rows;
};

/// Parses `text` (`name` in messages). Throws ParseError naming the file
/// and line for a cell that is not a number or a row of another length.
NumberTable parse_number_table(std::string_view text, const std::string& name);

/// Parses plate-table text (layout above). Throws ParseError for a column
/// count that is not 1 + 6 k (k ≥ 1), fewer than 2 rows, non-uniform or
/// non-increasing time, or a non-finite value.
Recording parse_plate_table(std::string_view text, const std::string& name, double cop_threshold = 10.0);

/// Reads a plate table from `path`.
Recording read_plate_table(const std::string& path, double cop_threshold = 10.0);

}  // namespace bodytwin::calib
