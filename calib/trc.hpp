#pragma once
/// \file
/// TRC marker files as OpenSim and Motion Analysis write them:
///   line 1  PathFileType 4 (X/Y/Z) <name>
///   line 2  DataRate CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames
///   line 3  their values
///   line 4  Frame# Time <marker 1> (2 empty cells) <marker 2> ...
///   line 5  X1 Y1 Z1 X2 ...
///   data    Frame#, Time (s), then x y z per marker in Units, tab separated.
/// Reading accepts LF, CRLF and CR line endings, blank cells and any NaN
/// spelling as missing, exponent notation, names misaligned with their
/// columns (taken in order), and rows shorter than the header (trailing
/// blanks). Values beyond the named markers are kept as markers named
/// "Unnamed<k>" with a warning. Units "mm", "cm", "m" are converted to metres.
/// Two markers of one name are a ParseError.

#include <string>
#include <string_view>

#include "calib/recording.hpp"

namespace bodytwin::calib {

Recording read_trc(const std::string& path);

/// Parses TRC text; `name` is used in messages and as Recording::source.
Recording read_trc_text(std::string_view text, const std::string& name);

struct TrcWriteOptions {
  /// Length unit of the file: "mm" or "m" ("" = the recording's source unit if it is one of these, else mm).
  std::string units;
  /// Text of a missing coordinate: OpenSim writes "NaN"; some tools expect "" (blank cells).
  std::string missing = "NaN";
  /// Windows line endings (CRLF) instead of LF.
  bool crlf = false;
  std::string validate() const;
};

/// TRC text of `rec` (all frames, all markers). `file_name` goes in line 1.
std::string trc_text(const Recording& rec, const std::string& file_name, const TrcWriteOptions& options = {});

/// Writes `rec` to `path` atomically; refuses to overwrite `rec.source`.
void write_trc(const Recording& rec, const std::string& path, const TrcWriteOptions& options = {});

}  // namespace bodytwin::calib
