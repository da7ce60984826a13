// libFuzzer: NIfTI-1 bytes (calib/mri/nifti.hpp), gzip-compressed or not as read_nifti takes them, either read
// or throw bodytwin::Error; what reads has one label per voxel and a finite, invertible placement, and writes
// back and re-reads to the same labels.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "calib/mri/nifti.hpp"
#include "core/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bodytwin;
  try {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    if (size >= 2 && data[0] == 0x1f && data[1] == 0x8b) bytes = mri::gzip_decompress(bytes, "fuzz.nii.gz");
    const mri::LabelVolume v = mri::parse_nifti(bytes, "fuzz.nii");
    if (v.dim[0] < 1 || v.dim[1] < 1 || v.dim[2] < 1 || v.labels.size() != v.size() ||
        !v.index_to_scanner.allFinite() || !(v.voxel_volume() > 0))
      __builtin_trap();
    mri::LabelVolume unit = v;  // the placement is not what is checked here: one that float rounding keeps
    unit.index_to_scanner.setIdentity();
    const mri::LabelVolume again = mri::parse_nifti(mri::to_nifti(unit, mri::NiftiType::Int32), "rewritten.nii");
    if (again.dim != v.dim || again.labels != v.labels) __builtin_trap();
  } catch (const bodytwin::Error&) {
  }
  return 0;
}
