// Slice-wise clean-up (OpenCV) and 2D label-image stacks.
#include <gtest/gtest.h>

#include <filesystem>

#include "calib/mri/cleanup.hpp"
#include "calib/mri/image_stack.hpp"
#include "calib/mri/voxel_inertia.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tests/calib/mri_phantom.hpp"

namespace bodytwin::mri {
namespace {

const std::string kTmp = std::string(BODYTWIN_TEST_TMP) + "/mri_stack_";

std::size_t count(const LabelVolume& v, int label) {
  return static_cast<std::size_t>(std::count(v.labels.begin(), v.labels.end(), label));
}

void fill_box(LabelVolume& v, int label, int i0, int i1, int j0, int j1, int k0, int k1) {
  for (int k = k0; k <= k1; ++k)
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) v.labels[v.index(i, j, k)] = label;
}

TEST(MriCleanup, RemovesIslandsFillsHolesReportsPerLabel) {
  // 1 mm voxels: a 20x20x5 block of label 1 ...
  LabelVolume v = LabelVolume::zeros(40, 40, 9, Eigen::Vector3d::Constant(1e-3));
  fill_box(v, 1, 5, 24, 5, 24, 2, 6);
  // ... with a 2x2 hole in slice 4 (4 mm² <= 1 cm²: filled),
  fill_box(v, 0, 10, 11, 10, 11, 4, 4);
  // a 12x12 hole in slice 3 (144 mm² > 1 cm²: kept),
  fill_box(v, 0, 8, 19, 8, 19, 3, 3);
  // a hole holding label 2 in slice 5 (tissue, not a hole: kept),
  fill_box(v, 2, 15, 16, 15, 16, 5, 5);
  // a lone 1-voxel speck in slice 4 (1 mm² < 4 mm²: removed),
  v.labels[v.index(33, 33, 4)] = 1;
  // and a 1x1 island continuing over slices 6-7 outside the block (kept: 3D structure).
  fill_box(v, 1, 33, 33, 5, 5, 6, 7);
  const std::size_t before = count(v, 1);

  const CleanupReport rep = clean_labels(v, CleanupOptions{}, {1, 2});
  ASSERT_EQ(rep.labels.size(), 2u);
  const LabelCleanup& l1 = rep.labels[0];
  EXPECT_EQ(l1.label, 1);
  EXPECT_EQ(l1.islands_removed, 1u);
  EXPECT_EQ(l1.voxels_removed, 1u);
  EXPECT_EQ(l1.holes_filled, 1u);
  EXPECT_EQ(l1.voxels_filled, 4u);
  EXPECT_EQ(v.labels[v.index(33, 33, 4)], 0);
  EXPECT_EQ(v.labels[v.index(10, 10, 4)], 1);
  EXPECT_EQ(v.labels[v.index(12, 12, 3)], 0);  // large hole kept
  EXPECT_EQ(v.labels[v.index(15, 15, 5)], 2);  // other tissue kept
  EXPECT_EQ(v.labels[v.index(33, 5, 6)], 1);   // continuing island kept
  EXPECT_EQ(count(v, 1), before - 1 + 4);
  EXPECT_EQ(rep.voxels_removed(), 1u);
  EXPECT_EQ(rep.voxels_filled(), 4u);
  // Label 2 is one 2x2 square (4 mm², not below the threshold): untouched.
  EXPECT_EQ(rep.labels[1].islands_removed, 0u);
  EXPECT_EQ(count(v, 2), 4u);

  // Without the cross-slice rule the thin column goes too; disabling both steps changes nothing.
  LabelVolume w = v;
  CleanupOptions strict;
  strict.keep_islands_continuing_across_slices = false;
  EXPECT_EQ(clean_labels(w, strict, {1}).labels[0].voxels_removed, 2u);
  LabelVolume u = v;
  CleanupOptions off;
  off.min_island_area = 0;
  off.max_hole_area = 0;
  clean_labels(u, off);
  EXPECT_EQ(u.labels, v.labels);
  CleanupOptions bad;
  bad.max_hole_area = -1;
  EXPECT_NE(bad.validate().find("max_hole_area"), std::string::npos);
  EXPECT_THROW(clean_labels(u, bad), InputError);
}

TEST(MriImageStack, PngSlicesGiveTheSameVolumeAndInertia) {
  const test::Phantom ph = test::ellipsoid(0.02, 0.015, 0.03, 1000);
  LabelVolume v = test::voxelize(ph, 2e-3);
  for (auto& l : v.labels) l *= 300;  // 16-bit labels above 255
  const std::string dir = kTmp + "png";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (int k = 0; k < v.dim[2]; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/slice_%03d.png", k);
    write_label_slice(v, k, dir + name);
  }
  const Eigen::Vector3d spacing(2e-3, 2e-3, 2e-3);
  const LabelVolume r = read_label_stack(list_label_images(dir), spacing, SliceOrder::Ascending);
  EXPECT_EQ(r.dim, v.dim);
  EXPECT_EQ(r.labels, v.labels);
  EXPECT_NEAR(r.voxel_volume(), 8e-9, 1e-20);
  // Same body up to the translation of the grid origin.
  std::vector<std::uint32_t> all;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (r.labels[i]) all.push_back(static_cast<std::uint32_t>(i));
  const LabelDensities rho({{300, 1000.0}});
  const InertialProperties a = voxel_inertia(v, all, rho), b = voxel_inertia(r, all, rho);
  EXPECT_NEAR(a.mass, b.mass, 1e-15);
  EXPECT_LT((a.inertia_com - b.inertia_com).norm(), 1e-15);
  // Descending order flips k.
  const LabelVolume d = read_label_stack(list_label_images(dir), spacing, SliceOrder::Descending);
  EXPECT_EQ(d.labels[d.index(3, 4, 0)], v.labels[v.index(3, 4, v.dim[2] - 1)]);
  EXPECT_EQ(d.labels[d.index(10, 10, v.dim[2] / 2)], v.labels[v.index(10, 10, v.dim[2] - 1 - v.dim[2] / 2)]);
}

TEST(MriImageStack, BadStacksGiveClearErrors) {
  const std::string dir = kTmp + "bad";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  EXPECT_THROW(list_label_images(dir), InputError);
  LabelVolume a = LabelVolume::zeros(8, 6, 1, Eigen::Vector3d::Constant(1e-3));
  LabelVolume b = LabelVolume::zeros(9, 6, 1, Eigen::Vector3d::Constant(1e-3));
  write_label_slice(a, 0, dir + "/s0.png");
  write_label_slice(b, 0, dir + "/s1.png");
  try {
    read_label_stack(list_label_images(dir), Eigen::Vector3d::Constant(1e-3), SliceOrder::Ascending);
    ADD_FAILURE() << "mismatched slices accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("all slices must match"), std::string::npos) << e.what();
  }
  write_file_atomic(dir + "/s1.png", "not a png at all");
  try {
    read_label_stack(list_label_images(dir), Eigen::Vector3d::Constant(1e-3), SliceOrder::Ascending);
    ADD_FAILURE() << "garbage accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("s1.png: OpenCV cannot decode"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_label_stack({dir + "/s0.png"}, Eigen::Vector3d(1e-3, 0, 1e-3), SliceOrder::Ascending), InputError);
  EXPECT_THROW(read_label_stack({dir + "/missing.png"}, Eigen::Vector3d::Constant(1e-3), SliceOrder::Ascending),
               InputError);
}

}  // namespace
}  // namespace bodytwin::mri
