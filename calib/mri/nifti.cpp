// NIfTI-1 reading and writing. Field offsets are those of struct nifti_1_header
// in nifti1.h; every multi-byte field is read through get<T>() so that both
// byte orders work.
#include "calib/mri/nifti.hpp"

#include <zlib.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::mri {
namespace {

constexpr int kHeaderSize = 348;

struct Reader {
  const std::string& bytes;
  bool swap;
  template <typename T>
  T get(std::size_t offset) const {
    T v;
    unsigned char b[sizeof(T)];
    std::memcpy(b, bytes.data() + offset, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
};

const char* type_name(int code) {
  switch (code) {
    case 1:
      return "binary";
    case 32:
      return "complex64";
    case 128:
      return "rgb24";
    case 1536:
      return "float128";
    case 1792:
      return "complex128";
    case 2048:
      return "complex256";
    case 2304:
      return "rgba32";
    default:
      return "unknown";
  }
}

int bytes_per_voxel(int code) {
  switch (code) {
    case 2:
    case 256:
      return 1;
    case 4:
    case 512:
      return 2;
    case 8:
    case 768:
    case 16:
      return 4;
    case 64:
    case 1024:
    case 1280:
      return 8;
    default:
      return 0;
  }
}

// Converts raw voxels of type T to int32 labels, applying slope/intercept.
template <typename T>
void convert(const Reader& r, std::size_t offset, std::size_t n, double slope, double inter, const LabelVolume& vol,
             std::vector<std::int32_t>& out, const std::string& source) {
  const bool scaled = slope != 0.0 && !(slope == 1.0 && inter == 0.0);
  out.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const T raw = r.get<T>(offset + v * sizeof(T));
    if (!scaled && std::is_integral<T>::value && sizeof(T) <= 2) {
      out[v] = static_cast<std::int32_t>(raw);
      continue;
    }
    const double x = scaled ? static_cast<double>(raw) * slope + inter : static_cast<double>(raw);
    if (!(x == std::floor(x)) || x < std::numeric_limits<std::int32_t>::min() ||
        x > std::numeric_limits<std::int32_t>::max()) {
      const std::size_t i = v % vol.dim[0], j = (v / vol.dim[0]) % vol.dim[1],
                        k = v / (std::size_t(vol.dim[0]) * vol.dim[1]);
      throw ParseError(
          source, "voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ") has value " +
                      std::to_string(x) +
                      ", which is not a whole-number label; pass a label (segmentation) volume, not an image");
    }
    out[v] = static_cast<std::int32_t>(x);
  }
}

double unit_to_metres(int xyzt_units, std::vector<std::string>* warnings, const std::string& source) {
  switch (xyzt_units & 0x07) {
    case 1:
      return 1.0;
    case 2:
      return 1e-3;
    case 3:
      return 1e-6;
    default:
      if (warnings) warnings->push_back(source + ": xyzt_units does not give a spatial unit; reading millimetres");
      return 1e-3;
  }
}

}  // namespace

std::string gzip_decompress(const std::string& bytes, const std::string& source) {
  z_stream zs{};
  if (inflateInit2(&zs, 15 + 32) != Z_OK) throw ParseError(source, "zlib could not start decompression");
  std::string out;
  // ISIZE (last 4 bytes, little-endian) is the uncompressed size modulo 2^32: a good first guess.
  std::size_t guess = bytes.size() * 4;
  if (bytes.size() >= 18) {
    std::uint32_t isize = 0;
    for (int b = 3; b >= 0; --b) isize = (isize << 8) | static_cast<unsigned char>(bytes[bytes.size() - 4 + b]);
    // deflate cannot exceed ~1032:1, so a larger ISIZE is garbage (a truncated file).
    if (isize <= bytes.size() * 1032) guess = std::max<std::size_t>(guess, isize);
  }
  out.resize(std::max<std::size_t>(guess, 1024));
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  std::size_t produced = 0;
  int rc = Z_OK;
  while (true) {
    if (produced == out.size()) out.resize(out.size() * 2);
    const std::size_t room = std::min<std::size_t>(out.size() - produced, 1u << 30);
    zs.next_out = reinterpret_cast<Bytef*>(&out[produced]);
    zs.avail_out = static_cast<uInt>(room);
    rc = inflate(&zs, Z_NO_FLUSH);
    produced += room - zs.avail_out;
    if (rc == Z_STREAM_END) {
      if (zs.avail_in == 0) break;
      inflateReset(&zs);  // a further gzip member follows
      continue;
    }
    if (rc == Z_OK) continue;
    if (rc == Z_BUF_ERROR && zs.avail_out == 0) continue;
    const std::string why = zs.msg ? zs.msg : "";
    inflateEnd(&zs);
    if (rc == Z_BUF_ERROR)
      throw ParseError(source, "truncated gzip stream (ends after " + std::to_string(produced) +
                                   " decompressed bytes); the file is incomplete, copy or export it again");
    throw ParseError(source, "corrupt gzip stream (" + (why.empty() ? "zlib error " + std::to_string(rc) : why) +
                                 "); the file is damaged, copy or export it again");
  }
  inflateEnd(&zs);
  out.resize(produced);
  return out;
}

std::string gzip_compress(const std::string& bytes) {
  z_stream zs{};
  // windowBits 15 + 16: gzip wrapper; level 6 is zlib's default trade-off.
  if (deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw InputError("zlib could not start compression");
  std::string out(deflateBound(&zs, bytes.size()) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  zs.next_out = reinterpret_cast<Bytef*>(&out[0]);
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw InputError("zlib compression failed (code " + std::to_string(rc) + ")");
  return out;
}

LabelVolume parse_nifti(const std::string& bytes, const std::string& source, std::vector<std::string>* warnings) {
  if (bytes.size() < kHeaderSize)
    throw ParseError(source, "only " + std::to_string(bytes.size()) + " bytes; a NIfTI-1 header needs 348");
  Reader r{bytes, false};
  std::int32_t sizeof_hdr = r.get<std::int32_t>(0);
  if (sizeof_hdr != kHeaderSize && sizeof_hdr != 540) {
    r.swap = true;
    sizeof_hdr = r.get<std::int32_t>(0);
  }
  const std::string magic(bytes.data() + 344, 3);
  if (sizeof_hdr == 540 || magic == "n+2")
    throw ParseError(source, "this is a NIfTI-2 file; only NIfTI-1 is supported (convert it, e.g. with nibabel)");
  if (sizeof_hdr != kHeaderSize || (magic != "n+1" && magic != "ni1"))
    throw ParseError(source, "not a NIfTI-1 file (sizeof_hdr " + std::to_string(r.get<std::int32_t>(0)) + ", magic '" +
                                 std::string(magic.c_str()) + "'; expected 348 and 'n+1')");
  if (magic == "ni1")
    throw ParseError(source, "two-file NIfTI (.hdr/.img, magic 'ni1') is not supported; convert it to a single .nii");

  LabelVolume vol;
  vol.source = source;
  const int ndim = r.get<std::int16_t>(40);
  if (ndim < 3 || ndim > 7)
    throw ParseError(source, "dim[0] = " + std::to_string(ndim) + "; a label volume needs 3 dimensions");
  for (int d = 0; d < 3; ++d) {
    vol.dim[d] = r.get<std::int16_t>(42 + 2 * d);
    if (vol.dim[d] < 1)
      throw ParseError(source,
                       "dim[" + std::to_string(d + 1) + "] = " + std::to_string(vol.dim[d]) + " is not positive");
  }
  for (int d = 3; d < ndim; ++d)
    if (r.get<std::int16_t>(42 + 2 * d) > 1)
      throw ParseError(source, "dim[" + std::to_string(d + 1) +
                                   "] = " + std::to_string(r.get<std::int16_t>(42 + 2 * d)) +
                                   "; only single 3D volumes are supported (extract one volume first)");
  const int datatype = r.get<std::int16_t>(70);
  const int bpv = bytes_per_voxel(datatype);
  if (bpv == 0 || datatype == 1280)
    throw ParseError(source, "datatype " + std::to_string(datatype) + " (" + type_name(datatype) +
                                 ") is not supported for labels; use an integer or float32/float64 volume");
  const double vox_offset = r.get<float>(108);
  if (!(vox_offset >= 348) || vox_offset != std::floor(vox_offset))
    throw ParseError(source,
                     "vox_offset " + std::to_string(vox_offset) + " is invalid (must be a whole number >= 352)");
  if (vox_offset > static_cast<double>(bytes.size()))  // also keeps the conversion below in range
    throw ParseError(source, "truncated: the voxels start at vox_offset " + std::to_string(vox_offset) +
                                 " but the file has " + std::to_string(bytes.size()) + " bytes");
  const std::size_t offset = static_cast<std::size_t>(vox_offset);
  const std::size_t nvox = vol.size();
  const std::size_t need = offset + nvox * bpv;
  if (bytes.size() < need)
    throw ParseError(source, "truncated: the header needs " + std::to_string(need) + " bytes (" + std::to_string(nvox) +
                                 " voxels of " + std::to_string(bpv) + " bytes from offset " + std::to_string(offset) +
                                 ") but the file has " + std::to_string(bytes.size()));

  // Placement.
  const double unit = unit_to_metres(static_cast<unsigned char>(bytes[123]), warnings, source);
  const int qform_code = r.get<std::int16_t>(252), sform_code = r.get<std::int16_t>(254);
  Eigen::Vector3d pixdim;
  for (int d = 0; d < 3; ++d) pixdim[d] = std::abs(r.get<float>(80 + 4 * d));
  Eigen::Matrix4d A = Eigen::Matrix4d::Identity();
  if (sform_code > 0) {
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c) A(row, c) = r.get<float>(280 + 16 * row + 4 * c);
  } else if (qform_code > 0) {
    const double b = r.get<float>(256), c = r.get<float>(260), d = r.get<float>(264);
    // a is implied by unit norm; rounding may push b²+c²+d² slightly above 1.
    const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
    const Eigen::Matrix3d R = Eigen::Quaterniond(a, b, c, d).normalized().toRotationMatrix();
    const double qfac = r.get<float>(76) < 0 ? -1.0 : 1.0;
    const Eigen::Vector3d scale(pixdim[0], pixdim[1], qfac * pixdim[2]);
    A.topLeftCorner<3, 3>() = R * scale.asDiagonal();
    for (int row = 0; row < 3; ++row) A(row, 3) = r.get<float>(268 + 4 * row);
  } else {
    if (warnings)
      warnings->push_back(source + ": neither sform nor qform is set; using diag(pixdim) with the origin at voxel 0");
    A.topLeftCorner<3, 3>() = pixdim.asDiagonal();
  }
  A.topRows<3>() *= unit;
  if (!A.allFinite() || std::abs(A.topLeftCorner<3, 3>().determinant()) <= 0)
    throw ParseError(source, "the voxel-to-scanner affine is singular or not finite; check pixdim, qform and sform");
  vol.index_to_scanner = A;

  double slope = r.get<float>(112), inter = r.get<float>(116);
  if (!std::isfinite(slope)) slope = 0;
  if (!std::isfinite(inter)) inter = 0;
  switch (datatype) {
    case 2:
      convert<std::uint8_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 256:
      convert<std::int8_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 4:
      convert<std::int16_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 512:
      convert<std::uint16_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 8:
      convert<std::int32_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 768:
      convert<std::uint32_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 1024:
      convert<std::int64_t>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 16:
      convert<float>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
    case 64:
      convert<double>(r, offset, nvox, slope, inter, vol, vol.labels, source);
      break;
  }
  return vol;
}

LabelVolume read_nifti(const std::string& path, std::vector<std::string>* warnings) {
  std::string bytes = read_file(path);
  const bool gz =
      bytes.size() >= 2 && static_cast<unsigned char>(bytes[0]) == 0x1f && static_cast<unsigned char>(bytes[1]) == 0x8b;
  if (gz) bytes = gzip_decompress(bytes, path);
  return parse_nifti(bytes, path, warnings);
}

namespace {
template <typename T>
void put(std::string& b, std::size_t offset, T v) {
  std::memcpy(&b[offset], &v, sizeof(T));
}
}  // namespace

std::string to_nifti(const LabelVolume& vol, NiftiType type) {
  const int code = static_cast<int>(type);
  const int bpv = bytes_per_voxel(code);
  const std::size_t n = vol.size();
  if (vol.labels.size() != n)
    throw InputError("to_nifti: the volume has " + std::to_string(vol.labels.size()) + " labels for " +
                     std::to_string(n) + " voxels");
  for (int d = 0; d < 3; ++d)
    if (vol.dim[d] < 1 || vol.dim[d] > 32767)
      throw InputError("to_nifti: dimension " + std::to_string(vol.dim[d]) + " does not fit NIfTI-1 (1..32767)");
  std::string b(352 + n * bpv, '\0');
  put<std::int32_t>(b, 0, kHeaderSize);
  put<std::int16_t>(b, 40, 3);
  for (int d = 0; d < 3; ++d) put<std::int16_t>(b, 42 + 2 * d, static_cast<std::int16_t>(vol.dim[d]));
  for (int d = 3; d < 7; ++d) put<std::int16_t>(b, 42 + 2 * d, 1);
  put<std::int16_t>(b, 70, static_cast<std::int16_t>(code));
  put<std::int16_t>(b, 72, static_cast<std::int16_t>(8 * bpv));
  const Eigen::Vector3d sp = vol.spacing() * 1e3;
  put<float>(b, 76, 1.0f);
  for (int d = 0; d < 3; ++d) put<float>(b, 80 + 4 * d, static_cast<float>(sp[d]));
  put<float>(b, 108, 352.0f);
  put<float>(b, 112, 1.0f);
  b[123] = 2;  // millimetres
  put<std::int16_t>(b, 254, 1);
  for (int row = 0; row < 3; ++row)
    for (int c = 0; c < 4; ++c)
      put<float>(b, 280 + 16 * row + 4 * c, static_cast<float>(vol.index_to_scanner(row, c) * 1e3));
  std::memcpy(&b[344], "n+1\0", 4);
  const auto check = [&](double lo, double hi) {
    for (std::size_t v = 0; v < n; ++v)
      if (vol.labels[v] < lo || vol.labels[v] > hi)
        throw InputError("to_nifti: label " + std::to_string(vol.labels[v]) +
                         " does not fit the chosen voxel type; choose a wider one");
  };
  char* out = &b[352];
  switch (type) {
    case NiftiType::UInt8:
      check(0, 255);
      for (std::size_t v = 0; v < n; ++v) out[v] = static_cast<char>(vol.labels[v]);
      break;
    case NiftiType::Int16:
      check(-32768, 32767);
      for (std::size_t v = 0; v < n; ++v) {
        const auto x = static_cast<std::int16_t>(vol.labels[v]);
        std::memcpy(out + 2 * v, &x, 2);
      }
      break;
    case NiftiType::Int32:
      std::memcpy(out, vol.labels.data(), 4 * n);
      break;
    case NiftiType::Float32:
      for (std::size_t v = 0; v < n; ++v) {
        const auto x = static_cast<float>(vol.labels[v]);
        std::memcpy(out + 4 * v, &x, 4);
      }
      break;
    case NiftiType::Float64:
      for (std::size_t v = 0; v < n; ++v) {
        const auto x = static_cast<double>(vol.labels[v]);
        std::memcpy(out + 8 * v, &x, 8);
      }
      break;
  }
  return b;
}

void write_nifti(const LabelVolume& volume, const std::string& path, NiftiType type) {
  std::string bytes = to_nifti(volume, type);
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  write_file_atomic(path, gz ? gzip_compress(bytes) : bytes);
}

}  // namespace bodytwin::mri
