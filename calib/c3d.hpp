#pragma once
/// \file
/// C3D files (c3d.org, "The C3D File Format User Guide"): reading every
/// processor type (Intel, DEC, MIPS/SGI), integer and float storage, all
/// parameter groups, events, long recordings (TRIAL fields) and force plates;
/// writing Intel files that read back to identical data.
///
/// What the reader trusts: the header's parameter-block and data-block
/// pointers, and the parameter section's counts. When the counts promise more
/// data than the file holds (a truncated file), it reads the frames that are
/// there and adds a warning; when the parameter section is damaged it keeps
/// the groups read so far and warns. A parameter section without any group
/// (c3d.org sample 20) is read from the header alone, with a warning: points
/// M001, M002, ..., analog channels A001, ... in raw counts, lengths in mm.
/// It throws ParseError (file and byte offset in the message) only when
/// neither the parameters nor the header describe usable data.
/// Every point gets a name of its own, with a warning: POINT<n> (n its number
/// from 1) when its label is missing or blank, <label>_2 (_3, ...) when an
/// earlier point has the same label.
/// Allocations are bounded by the file size, never by a count in the file.

#include <cstddef>
#include <string>

#include "calib/recording.hpp"

namespace bodytwin::calib {

/// Force-plate processing while reading.
struct ForcePlateOptions {
  /// Force normal to the plate (N, in magnitude) below which the centre of pressure is
  /// undefined (NaN). Default 10 N: below that the COP of a plate's noise wanders far
  /// outside the plate.
  double cop_threshold = 10.0;
  std::string validate() const;
};

struct C3DReadOptions {
  ForcePlateOptions plates;
  std::string validate() const;
};

/// Reads a C3D file. Positions are converted from POINT:UNITS to metres.
Recording read_c3d(const std::string& path, const C3DReadOptions& options = {});

/// Reads a C3D image held in memory; `name` is used in messages (fuzzing, tests).
Recording read_c3d_memory(const void* data, std::size_t size, const std::string& name,
                          const C3DReadOptions& options = {});

struct C3DWriteOptions {
  /// Storage of the written file; default: the same as `rec.c3d` (the source's), float for
  /// recordings that did not come from a C3D file.
  enum class Storage { Source, Float, Integer };
  Storage storage = Storage::Source;
  /// Integer storage: |POINT:SCALE| in file units per count; 0 = the source's scale, or the
  /// smallest that fits the largest coordinate in 16 bits.
  double point_scale = 0.0;
  std::string validate() const;
};

/// Serialises `rec` as an Intel-processor C3D image (header, parameters, data).
std::string c3d_bytes(const Recording& rec, const C3DWriteOptions& options = {});

/// Writes `rec` to `path` atomically; refuses to overwrite `rec.source`.
void write_c3d(const Recording& rec, const std::string& path, const C3DWriteOptions& options = {});

}  // namespace bodytwin::calib
