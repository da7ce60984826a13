// The real TotalSegmentator volumes in data/segmentation: reading, label
// counts, and bone mass properties from the voxels.
#include <gtest/gtest.h>

#include "calib/mri/label_map.hpp"
#include "calib/mri/mri_inertia.hpp"
#include "calib/mri/nifti.hpp"
#include "calib/mri/voxel_inertia.hpp"

namespace bodytwin::mri {
namespace {

const std::string kDir = std::string(BODYTWIN_DATA_DIR) + "/segmentation/";

std::vector<std::uint32_t> with_label(const LabelVolume& v, int label) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v.labels[i] == label) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

TEST(MriReal, TotalSegmentatorFullVolumeHeaderAndCounts) {
  std::vector<std::string> warnings;
  const LabelVolume v = read_nifti(kDir + "v1_5de6e4d_example_seg_full.nii.gz", &warnings);
  // The file leaves xyzt_units at 0: read as millimetres, with a warning.
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("millimetres"), std::string::npos);
  EXPECT_EQ(v.dim, (std::array<int, 3>{{122, 101, 112}}));
  EXPECT_NEAR(v.voxel_volume(), 27e-9, 1e-15);
  EXPECT_LT((v.index_to_scanner.topRightCorner<3, 1>() - Eigen::Vector3d(-0.17795633, 0.011319, 0.09430176)).norm(),
            1e-7);
  const auto counts = label_counts(v);
  std::map<int, std::size_t> c(counts.begin(), counts.end());
  EXPECT_EQ(c[88], 2267u);
  EXPECT_EQ(c[89], 3782u);
  EXPECT_EQ(c[90], 13914u);
  EXPECT_EQ(c[91], 13910u);
  EXPECT_EQ(c.rbegin()->first, 104);
}

TEST(MriReal, FemurAndHipMassFromVoxels) {
  const LabelVolume full = read_nifti(kDir + "v1_5de6e4d_example_seg_full.nii.gz");
  const double rho = default_tissue_densities().at("whole_bone");
  const LabelDensities d({{88, rho}, {90, rho}, {1, rho}});
  const InertialProperties femur = voxel_inertia(full, with_label(full, 88), d);
  const InertialProperties hip = voxel_inertia(full, with_label(full, 90), d);
  // Volume is exactly voxel count × voxel volume; mass = volume × density.
  EXPECT_NEAR(femur.volume, 2267 * 27e-9, 1e-12);
  EXPECT_NEAR(hip.volume, 13914 * 27e-9, 1e-12);
  EXPECT_NEAR(femur.mass, femur.volume * rho, 1e-9);
  // Plausible: a proximal femur (head, neck, trochanters: ~61 cm³) of 50-200 g,
  // an adult hip bone (os coxae) of 0.3-1 kg.
  EXPECT_GT(femur.mass, 0.05);
  EXPECT_LT(femur.mass, 0.2);
  EXPECT_GT(hip.mass, 0.3);
  EXPECT_LT(hip.mass, 1.0);
  // Left and right femora are a hip width apart; the left hip bone is on the left femur's side.
  const InertialProperties femur_r = voxel_inertia(full, with_label(full, 89), LabelDensities({{89, rho}}));
  EXPECT_GT(std::abs(femur.com.x() - femur_r.com.x()), 0.1);  // hips ~0.15-0.2 m apart
  EXPECT_LT(std::abs(femur.com.x() - hip.com.x()), std::abs(femur_r.com.x() - hip.com.x()));
  // Principal moments positive and satisfying the triangle inequality.
  EXPECT_GT(femur.principal_moments[0], 0);
  EXPECT_LE(femur.principal_moments[2], femur.principal_moments[0] + femur.principal_moments[1]);

  // The binary mask file gives the same body voxel for voxel.
  const LabelVolume mask = read_nifti(kDir + "v1_5de6e4d_mask_femur_left.nii.gz");
  const InertialProperties m = voxel_inertia(mask, with_label(mask, 1), d);
  EXPECT_EQ(m.voxel_count, 2267u);
  EXPECT_LT((m.com - femur.com).norm(), 1e-12);
  EXPECT_LT((m.inertia_com - femur.inertia_com).norm(), 1e-12);
}

TEST(MriReal, PipelineEndToEndOnTotalSegmentator) {
  const LabelMap map = parse_label_map(
      "labels:\n  88: {segment: femur_l, tissue: whole_bone}\n  90: {segment: hip_l, tissue: whole_bone}\n", "ts.yaml");
  // Without clean-up and outlier removal every labelled voxel counts.
  LabelVolume raw = read_nifti(kDir + "v1_5de6e4d_example_seg_full.nii.gz");
  MriInertiaOptions plain;
  plain.clean = false;
  plain.cloud.remove_outliers = false;
  const MriInertiaSummary a = compute_mri_inertia(raw, map, plain);
  ASSERT_EQ(a.segments.size(), 2u);
  EXPECT_EQ(a.segments[0].name, "femur_l");
  EXPECT_EQ(a.segments[0].scanner.voxel_count, 2267u);
  EXPECT_NEAR(a.segments[0].scanner.volume, 2267 * 27e-9, 1e-12);
  EXPECT_EQ(a.segments[1].scanner.voxel_count, 13914u);
  EXPECT_NEAR(a.segments[0].scanner.mass, 2267 * 27e-9 * 1330, 1e-9);
  EXPECT_TRUE(a.segments[0].pcl.done);
  EXPECT_LT(a.segments[0].pcl.centroid_distance, 1e-6);  // one tissue: same centroid as the voxel COM

  // With the defaults, the counts change exactly by what clean-up and outlier removal report.
  LabelVolume v = read_nifti(kDir + "v1_5de6e4d_example_seg_full.nii.gz");
  const MriInertiaSummary b = compute_mri_inertia(v, map, MriInertiaOptions{});
  ASSERT_EQ(b.cleanup.labels.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    const LabelCleanup& c = b.cleanup.labels[s];
    const SegmentResult& r = b.segments[s];
    EXPECT_EQ(r.scanner.voxel_count + c.voxels_removed + r.outliers_removed,
              a.segments[s].scanner.voxel_count + c.voxels_filled)
        << r.name;
    // Clean-up and outliers touch well under 1 % of the bone.
    EXPECT_LT(std::abs(r.scanner.mass / a.segments[s].scanner.mass - 1), 0.01) << r.name;
  }
}

}  // namespace
}  // namespace bodytwin::mri
