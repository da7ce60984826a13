#pragma once
/// \file
/// NIfTI-1 label volumes (single-file .nii, and .nii.gz through zlib).
///
/// Reading follows nifti1.h (NIfTI DFWG, 2004):
/// - header: 348 bytes, either byte order (detected from sizeof_hdr), magic
///   "n+1" (the voxels follow at vox_offset >= 352). The two-file "ni1"
///   (.hdr/.img) variant and NIfTI-2 are rejected with a message saying so.
/// - dim[0] = 3 (4 or 5 accepted when the extra dimensions are 1).
/// - datatypes: uint8, int8, int16, uint16, int32, uint32, int64, float32 and
///   float64 (TotalSegmentator writes float64 labels). Voxel values are scaled
///   by scl_slope/scl_inter when scl_slope != 0 and must then be whole numbers
///   within int32 (a label volume); anything else is a ParseError naming the
///   first offending voxel.
/// - placement (index_to_scanner): the sform (srow_x/y/z) when sform_code > 0,
///   else the qform (quaternion b, c, d, qoffset, pixdim and qfac = pixdim[0])
///   when qform_code > 0, else NIfTI's "method 1" diag(pixdim) (a warning).
///   This is the preference of nibabel and ITK for label data. xyzt_units gives
///   the spatial unit (m, mm, µm; unset is read as mm, the common convention);
///   the result is always in metres.

#include <string>
#include <vector>

#include "calib/mri/label_volume.hpp"

namespace bodytwin::mri {

/// Reads a .nii or .nii.gz label volume. Throws ParseError("<path>: ...") for a
/// wrong magic, unsupported datatype or dimension, a truncated or corrupt gzip
/// stream, too few voxel bytes, and non-integral labels. Non-fatal oddities
/// (no qform/sform) are appended to `warnings` when given.
LabelVolume read_nifti(const std::string& path, std::vector<std::string>* warnings = nullptr);

/// Parses NIfTI bytes already in memory (uncompressed); `source` names them in errors.
LabelVolume parse_nifti(const std::string& bytes, const std::string& source,
                        std::vector<std::string>* warnings = nullptr);

/// Voxel types that write_nifti can store.
enum class NiftiType { UInt8 = 2, Int16 = 4, Int32 = 8, Float32 = 16, Float64 = 64 };

/// The NIfTI-1 bytes of `volume` (sform_code = 1 "scanner", qform_code = 0,
/// srow = index_to_scanner in mm, pixdim = edge lengths in mm, xyzt_units = mm).
std::string to_nifti(const LabelVolume& volume, NiftiType type = NiftiType::Int16);

/// Writes `to_nifti` to `path` atomically, gzip-compressed when the name ends
/// in ".gz". Throws InputError if a label does not fit `type`.
void write_nifti(const LabelVolume& volume, const std::string& path, NiftiType type = NiftiType::Int16);

/// gzip-compresses / -decompresses bytes (zlib). `source` names the data in errors.
std::string gzip_compress(const std::string& bytes);
std::string gzip_decompress(const std::string& bytes, const std::string& source);

}  // namespace bodytwin::mri
