#pragma once
/// \file
/// bodytwin's marker CSV layout (comma separated, one row per frame):
///
///   # bodytwin markers: units=m rate_hz=250 first_frame=1
///   frame,time,LASI_x,LASI_y,LASI_z,RASI_x,RASI_y,RASI_z,...
///   1,0,0.1021,-0.0712,0.9344,...
///
/// - Lines starting with '#' are comments; the first may carry `units=`
///   (m, cm or mm; default m), `rate_hz=` (default: from the time column) and
///   `first_frame=` (default: the first row's frame).
/// - Columns: `frame` (integer), `time` (s), then three columns per marker
///   named `<marker>_x`, `<marker>_y`, `<marker>_z` (lab frame).
/// - A missing coordinate is an empty cell or NaN (any spelling).
/// Writing always uses metres and the shortest exact decimal form.

#include <string>
#include <string_view>

#include "calib/recording.hpp"

namespace bodytwin::calib {

Recording read_marker_csv(const std::string& path);
/// Parses CSV text; `name` is used in messages and as Recording::source.
Recording read_marker_csv_text(std::string_view text, const std::string& name);

std::string marker_csv_text(const Recording& rec);
/// Writes `rec` to `path` atomically; refuses to overwrite `rec.source`.
void write_marker_csv(const Recording& rec, const std::string& path);

}  // namespace bodytwin::calib
