// NIfTI-1 reading: affine handling (oblique sform, qform, anisotropic spacing,
// units), every supported datatype, and clear errors for corrupt files.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>

#include "calib/mri/nifti.hpp"
#include "calib/mri/voxel_inertia.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace bodytwin::mri {
namespace {

const std::string kTmp = std::string(BODYTWIN_TEST_TMP) + "/mri_nifti_";

template <typename T>
void poke(std::string& b, std::size_t off, T v) {
  std::memcpy(&b[off], &v, sizeof(T));
}

// An ellipsoid (semi-axes 40, 28, 60 mm, centre c) sampled on an oblique,
// sheared, anisotropic grid: edge vectors are the columns of E [m].
LabelVolume oblique_ellipsoid(Eigen::Matrix3d* E_out, Eigen::Vector3d* c_out) {
  const Eigen::Matrix3d Rg = Eigen::AngleAxisd(0.7, Eigen::Vector3d(-1, 0.5, 2).normalized()).toRotationMatrix();
  Eigen::Matrix3d S = Eigen::Vector3d(0.8e-3, 1.2e-3, 2.0e-3).asDiagonal();
  S(0, 2) = 0.3e-3;  // shear: the k edge leans along i
  const Eigen::Matrix3d E = Rg * S;
  const Eigen::Vector3d c(0.02, -0.1, 0.3);
  // Index range covering the ellipsoid's bounding sphere (radius 0.065).
  const Eigen::Matrix3d Ei = E.inverse();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (int s = 0; s < 8; ++s) {
    const Eigen::Vector3d corner = c + 0.065 * Eigen::Vector3d(s & 1 ? 1 : -1, s & 2 ? 1 : -1, s & 4 ? 1 : -1);
    const Eigen::Vector3d idx = Ei * corner;
    lo = lo.cwiseMin(idx), hi = hi.cwiseMax(idx);
  }
  const Eigen::Vector3i n = (hi - lo).array().ceil().cast<int>() + 2;
  LabelVolume v = LabelVolume::zeros(n[0], n[1], n[2], Eigen::Vector3d::Ones());
  v.index_to_scanner.topLeftCorner<3, 3>() = E;
  v.index_to_scanner.topRightCorner<3, 1>() = E * (lo.array().floor().matrix() - Eigen::Vector3d::Ones());
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const Eigen::Vector3d d = v.centre(i, j, k) - c;
        if (std::pow(d.x() / 0.04, 2) + std::pow(d.y() / 0.028, 2) + std::pow(d.z() / 0.06, 2) <= 1)
          v.labels[v.index(i, j, k)] = 7;
      }
  *E_out = E;
  *c_out = c;
  return v;
}

std::vector<std::uint32_t> all_labelled(const LabelVolume& v) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v.labels[i] > 0) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

TEST(MriNifti, ObliqueShearedAnisotropicSformRoundTrip) {
  Eigen::Matrix3d E;
  Eigen::Vector3d c;
  const LabelVolume v = oblique_ellipsoid(&E, &c);
  const std::string path = kTmp + "oblique.nii.gz";
  write_nifti(v, path, NiftiType::Int16);
  std::vector<std::string> warnings;
  const LabelVolume r = read_nifti(path, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(r.dim, v.dim);
  EXPECT_EQ(r.labels, v.labels);
  // sform is stored as float32 millimetres.
  EXPECT_LT((r.index_to_scanner - v.index_to_scanner).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_NEAR(r.spacing()[2], std::hypot(2.0e-3, 0.3e-3), 1e-9);
  // Mass properties in the scanner frame match the analytic ellipsoid (axes along scanner x, y, z).
  const double rho = 1000, m = rho * 4.0 / 3.0 * M_PI * 0.04 * 0.028 * 0.06;
  const InertialProperties p = voxel_inertia(r, all_labelled(r), LabelDensities({{7, rho}}));
  EXPECT_NEAR(p.mass, m, 0.01 * m);
  EXPECT_LT((p.com - c).norm(), 2e-4);
  const Eigen::Vector3d I(m / 5 * (0.028 * 0.028 + 0.06 * 0.06), m / 5 * (0.04 * 0.04 + 0.06 * 0.06),
                          m / 5 * (0.04 * 0.04 + 0.028 * 0.028));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(p.inertia_com(a, a), I[a], 0.015 * I[a]) << a;
  EXPECT_LT(std::abs(p.inertia_com(0, 1)), 0.01 * I[0]);
  // Smallest moment about z (longest semi-axis), largest about y.
  EXPECT_LT(std::acos(std::min(1.0, std::abs(p.principal_axes.col(0).dot(Eigen::Vector3d::UnitZ())))) * 180 / M_PI,
            1.0);
  EXPECT_LT(std::acos(std::min(1.0, std::abs(p.principal_axes.col(2).dot(Eigen::Vector3d::UnitY())))) * 180 / M_PI,
            1.0);
}

TEST(MriNifti, QformWithQfacAndUnits) {
  LabelVolume v = LabelVolume::zeros(4, 5, 6, Eigen::Vector3d(1e-3, 1e-3, 1e-3));
  v.labels[v.index(1, 2, 3)] = 3;
  std::string b = to_nifti(v, NiftiType::UInt8);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 0.6, 0.8)));
  poke<std::int16_t>(b, 254, 0);  // no sform
  poke<std::int16_t>(b, 252, 1);  // qform: scanner
  poke<float>(b, 76, -1.0f);      // qfac = -1: k axis flipped
  poke<float>(b, 80, 0.5f), poke<float>(b, 84, 0.7f), poke<float>(b, 88, 2.5f);
  poke<float>(b, 256, float(q.x())), poke<float>(b, 260, float(q.y())), poke<float>(b, 264, float(q.z()));
  poke<float>(b, 268, 10.f), poke<float>(b, 272, -20.f), poke<float>(b, 276, 30.f);
  const LabelVolume r = parse_nifti(b, "q.nii");
  Eigen::Matrix3d expect = q.toRotationMatrix() * Eigen::Vector3d(0.5e-3, 0.7e-3, -2.5e-3).asDiagonal();
  EXPECT_LT((r.edges() - expect).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.index_to_scanner.topRightCorner<3, 1>() - Eigen::Vector3d(0.01, -0.02, 0.03)).norm(), 1e-9);
  EXPECT_NEAR(r.voxel_volume(), 0.5e-3 * 0.7e-3 * 2.5e-3, 1e-15);
  // xyzt_units = 1 (metres): the same numbers are metres.
  b[123] = 1;
  EXPECT_NEAR(parse_nifti(b, "q.nii").spacing()[2], 2.5, 1e-6);
  // Neither qform nor sform: diag(pixdim) with a warning.
  poke<std::int16_t>(b, 252, 0);
  b[123] = 2;
  std::vector<std::string> w;
  const LabelVolume d = parse_nifti(b, "plain.nii", &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("neither sform nor qform"), std::string::npos);
  EXPECT_LT((d.edges().diagonal() - Eigen::Vector3d(0.5e-3, 0.7e-3, 2.5e-3)).norm(), 1e-9);
}

TEST(MriNifti, EveryDatatypeAndScaling) {
  LabelVolume v = LabelVolume::zeros(3, 2, 2, Eigen::Vector3d::Constant(2e-3));
  for (std::size_t i = 0; i < v.size(); ++i) v.labels[i] = static_cast<int>(i * 7 % 13);
  for (NiftiType t : {NiftiType::UInt8, NiftiType::Int16, NiftiType::Int32, NiftiType::Float32, NiftiType::Float64}) {
    const std::string path = kTmp + "type" + std::to_string(int(t)) + ".nii";
    write_nifti(v, path, t);
    EXPECT_EQ(read_nifti(path).labels, v.labels) << int(t);
  }
  // scl_slope/scl_inter are applied: stored 0..12 -> labels 10 + 2·x.
  std::string b = to_nifti(v, NiftiType::Int16);
  poke<float>(b, 112, 2.0f), poke<float>(b, 116, 10.0f);
  const LabelVolume s = parse_nifti(b, "scaled.nii");
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_EQ(s.labels[i], 10 + 2 * v.labels[i]);
  // Values beyond a voxel type are refused when writing.
  v.labels[0] = 300;
  EXPECT_THROW(to_nifti(v, NiftiType::UInt8), InputError);
}

std::string error_of(const std::string& bytes, const std::string& name) {
  const std::string path = kTmp + name;
  write_file_atomic(path, bytes);
  try {
    read_nifti(path);
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << name << " was accepted";
  return "";
}

TEST(MriNifti, CorruptAndUnsupportedFilesGiveClearErrors) {
  LabelVolume v = LabelVolume::zeros(20, 20, 20, Eigen::Vector3d::Constant(1e-3));
  for (std::size_t i = 0; i < v.size(); ++i) v.labels[i] = static_cast<int>(i % 5);
  const std::string good = to_nifti(v, NiftiType::Float64);

  std::string b = good;
  std::memcpy(&b[344], "xyz\0", 4);
  EXPECT_NE(error_of(b, "magic.nii").find("not a NIfTI-1 file"), std::string::npos);
  b = good;
  std::memcpy(&b[344], "ni1\0", 4);
  EXPECT_NE(error_of(b, "pair.nii").find(".hdr/.img"), std::string::npos);
  b = good;
  poke<std::int32_t>(b, 0, 540);
  EXPECT_NE(error_of(b, "v2.nii").find("NIfTI-2"), std::string::npos);
  b = good;
  poke<std::int16_t>(b, 70, 32);
  EXPECT_NE(error_of(b, "complex.nii").find("datatype 32 (complex64) is not supported"), std::string::npos);
  b = good;
  poke<std::int16_t>(b, 40, 4), poke<std::int16_t>(b, 48, 3);
  EXPECT_NE(error_of(b, "4d.nii").find("single 3D volumes"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, good.size() - 100), "short.nii").find("truncated"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, 200), "tiny.nii").find("348"), std::string::npos);
  b = good;
  const double half = 2.5;
  std::memcpy(&b[352 + 8 * 17], &half, 8);
  EXPECT_NE(error_of(b, "float.nii").find("not a whole-number label"), std::string::npos);

  const std::string gz = gzip_compress(good);
  EXPECT_NE(error_of(gz.substr(0, gz.size() / 2), "cut.nii.gz").find("truncated gzip"), std::string::npos);
  std::string bad = gz;
  for (std::size_t i = 20; i < 60; ++i) bad[i] = static_cast<char>(bad[i] ^ 0x5a);
  EXPECT_NE(error_of(bad, "garbled.nii.gz").find("gzip"), std::string::npos);
  EXPECT_THROW(read_nifti(kTmp + "does-not-exist.nii"), InputError);
}

// Found by the NIfTI fuzzer: a vox_offset beyond the file (here 1.7e38) was
// converted to a byte offset before the size check (undefined behaviour; a
// value near 2^64 would have wrapped the check and read outside the file).
TEST(MriNifti, AVoxelOffsetBeyondTheFileIsTruncation) {
  std::string b = to_nifti(LabelVolume::zeros(2, 2, 2, Eigen::Vector3d::Constant(1e-3)), NiftiType::UInt8);
  for (const float offset : {1.7014118e38f, 1.8446744e19f, 4096.0f}) {
    poke<float>(b, 108, offset);
    EXPECT_NE(error_of(b, "offset.nii").find("truncated: the voxels start at vox_offset"), std::string::npos) << offset;
  }
}

}  // namespace
}  // namespace bodytwin::mri
