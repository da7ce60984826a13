// Segment clouds (grouping, cuts, outliers, PCL cross-check), the whole
// pipeline with registration, the JSON/CSV reports and the merge into a model.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "calib/mri/model_merge.hpp"
#include "calib/mri/mri_inertia.hpp"
#include "core/error.hpp"
#include "model/fullbody_template.hpp"
#include "tests/calib/mri_phantom.hpp"

namespace bodytwin::mri {
namespace {

LabelMap frustum_map() {
  return parse_label_map(
      "labels:\n  1: {segment: thigh_r, tissue: muscle}\n  2: {segment: thigh_r, tissue: cortical_bone}\n", "map.yaml");
}

TEST(MriClouds, GroupsLabelsAppliesCutsAndRejectsEmptySegments) {
  const test::Phantom ph = test::two_tissue_frustum(0.05, 0.035, 0.25, 0.01, 1050, 1920);
  const LabelVolume v = test::voxelize(ph, 2e-3);
  LabelMap map = frustum_map();
  std::vector<SegmentCloud> c = segment_clouds(v, map);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].labels, (std::vector<std::int32_t>{1, 2}));
  const std::size_t n = c[0].voxels.size();
  // A plane through the frustum's middle (perpendicular to its axis) splits it in two.
  const Eigen::Vector3d mid = test::phantom_offset() + test::phantom_rotation() * Eigen::Vector3d(0, 0, 0.125);
  map.cuts.push_back({"thigh_r", mid, test::phantom_rotation().col(2), "distal", "proximal"});
  c = segment_clouds(v, map);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].name, "distal");
  EXPECT_EQ(c[0].voxels.size() + c[1].voxels.size(), n);
  EXPECT_LT(c[0].voxels.size(), c[1].voxels.size());   // the distal end is thinner
  map.cuts[0].point = mid + 0.5 * map.cuts[0].normal;  // beyond the body
  EXPECT_THROW(segment_clouds(v, map), InputError);

  std::vector<std::string> warnings;
  LabelMap extra =
      parse_label_map("labels:\n  1: {segment: a, tissue: muscle}\n  5: {segment: a, tissue: muscle}\n", "m.yaml");
  segment_clouds(v, extra, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("label 5 of segment 'a' has no voxels"), std::string::npos);
  const LabelMap empty_segment =
      parse_label_map("labels:\n  1: {segment: a, tissue: muscle}\n  5: {segment: b, tissue: muscle}\n", "m.yaml");
  try {
    segment_clouds(v, empty_segment);
    ADD_FAILURE() << "empty segment accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segment 'b' is empty (label 5 has no voxels)"), std::string::npos)
        << e.what();
  }
  const LabelMap none = parse_label_map("labels:\n  9: {segment: a, tissue: muscle}\n", "m.yaml");
  EXPECT_THROW(segment_clouds(v, none), InputError);
}

TEST(MriClouds, OutlierRemovalDropsStraySpecksOnly) {
  const test::Phantom ph = test::ellipsoid(0.03, 0.02, 0.05, 1000);
  LabelVolume v = test::voxelize(ph, 2e-3);
  const LabelMap map = parse_label_map("labels:\n  1: {segment: s, tissue: muscle}\n", "m.yaml");
  const std::size_t n_body = segment_clouds(v, map)[0].voxels.size();
  v.labels[v.index(1, 1, 1)] = 1;  // stray voxels in the grid corner, far from the body
  v.labels[v.index(v.dim[0] - 2, 1, 2)] = 1;
  SegmentCloud c = segment_clouds(v, map)[0];
  ASSERT_EQ(c.voxels.size(), n_body + 2);
  EXPECT_EQ(remove_outliers(v, map, c, CloudOptions{}), 2u);
  EXPECT_EQ(c.voxels.size(), n_body);
  EXPECT_EQ(c.outliers_removed, 2u);
  CloudOptions off;
  off.remove_outliers = false;
  SegmentCloud d = segment_clouds(v, map)[0];
  EXPECT_EQ(remove_outliers(v, map, d, off), 0u);
  off.outlier_neighbours = 0;
  EXPECT_NE(off.validate().find("outlier_neighbours"), std::string::npos);
}

TEST(MriClouds, PclCrossCheckAgreesWithVoxelAxes) {
  const LabelMap map = parse_label_map("labels:\n  1: {segment: s, tissue: muscle}\n", "m.yaml");
  const LabelVolume e = test::voxelize(test::ellipsoid(0.04, 0.025, 0.07, 1000), 2e-3);
  const SegmentCloud c = segment_clouds(e, map)[0];
  const InertialProperties p = voxel_inertia(e, c.voxels, LabelDensities({{1, 1050.0}}));
  const PclCrossCheck x = pcl_cross_check(e, c.voxels, LabelDensities({{1, 1050.0}}), p, CloudOptions{});
  ASSERT_TRUE(x.done);
  ASSERT_LT(c.voxels.size(), 50000u);  // below the subsampling limit: PCL sees every voxel
  EXPECT_EQ(x.points, c.voxels.size());
  EXPECT_LT(x.centroid_distance, 1e-6);
  for (int a = 0; a < 3; ++a) EXPECT_LT(x.axis_deviation_deg[a], 0.1) << a;
  // A cylinder's transverse axes are not unique: reported as NaN, its long axis still checked.
  const LabelVolume cy = test::voxelize(test::solid_cylinder(0.02, 0.12, 1000), 2e-3);
  const SegmentCloud cc = segment_clouds(cy, map)[0];
  const InertialProperties q = voxel_inertia(cy, cc.voxels, LabelDensities({{1, 1050.0}}));
  CloudOptions few;
  few.cross_check_max_points = 5000;  // subsampled
  const PclCrossCheck y = pcl_cross_check(cy, cc.voxels, LabelDensities({{1, 1050.0}}), q, few);
  EXPECT_LE(y.points, 5000u);
  EXPECT_LT(y.axis_deviation_deg[0], 1.0);
  EXPECT_TRUE(std::isnan(y.axis_deviation_deg[1]));
  EXPECT_TRUE(std::isnan(y.axis_deviation_deg[2]));
}

// The frustum scanned in a known pose: body frame of thigh_r (template) ->
// scanner by the phantom pose. Three landmarks register it back, and the merge
// puts the MRI inertia into the model.
TEST(MriPipeline, TwoTissueLimbEndToEndWithRegistrationAndMerge) {
  const test::Phantom ph = test::two_tissue_frustum(0.05, 0.035, 0.25, 0.01, 1050, 1920);
  LabelVolume v = test::voxelize(ph, 1e-3);
  LabelMap map = frustum_map();
  // Phantom body frame = thigh_r body frame shifted by 0.4 m down its axis:
  // p_scanner = R (p_body_phantom) + c, p_thigh = p_body_phantom - (0, 0, 0.4).
  const Eigen::Matrix3d& R = test::phantom_rotation();
  const Eigen::Vector3d& c0 = test::phantom_offset();
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, 0, 0),
                                   Eigen::Vector3d(0, 0.04, 0.25), Eigen::Vector3d(-0.03, 0.01, 0.1)}) {
    Landmark l;
    l.scanner = R * q + c0;
    l.model = q - Eigen::Vector3d(0, 0, 0.4);
    l.has_model_point = true;
    map.landmarks["thigh_r"].push_back(l);
  }
  MriInertiaOptions opt;
  std::vector<std::string> progress;
  opt.progress = [&](const std::string& line) { progress.push_back(line); };
  const MriInertiaSummary s = compute_mri_inertia(v, map, opt);
  ASSERT_FALSE(progress.empty()) << "one line per stage";
  EXPECT_EQ(progress.front().rfind("[", 0), 0u) << progress.front();
  EXPECT_NE(progress.front().find(" s] "), std::string::npos) << progress.front();
  ASSERT_EQ(s.segments.size(), 1u);
  const SegmentResult& r = s.segments[0];
  EXPECT_NEAR(r.scanner.mass, ph.truth.mass, 0.005 * ph.truth.mass);
  ASSERT_EQ(r.tissues.size(), 2u);
  EXPECT_EQ(r.tissues[0].tissue, "cortical_bone");
  EXPECT_NEAR(r.tissues[0].mass + r.tissues[1].mass, r.scanner.mass, 1e-12);
  EXPECT_NEAR(r.tissues[0].mass, 1920 * M_PI * 0.01 * 0.01 * 0.25, 0.02 * r.tissues[0].mass);
  EXPECT_EQ(r.outliers_removed, 0u);
  // The mass profile along the long axis integrates to the mass; its largest
  // value is the proximal cross-section ρ_m π (R1² - rc²) + ρ_b π rc².
  ASSERT_GE(r.profile_density.size(), 50u);
  const double width = r.profile_position[1] - r.profile_position[0];
  double integral = 0;
  for (double d : r.profile_density) integral += d * width;
  EXPECT_NEAR(integral, r.scanner.mass, 1e-9 * r.scanner.mass);
  const double proximal = 1050 * M_PI * (0.05 * 0.05 - 0.01 * 0.01) + 1920 * M_PI * 0.01 * 0.01;
  EXPECT_NEAR(*std::max_element(r.profile_density.begin(), r.profile_density.end()), proximal, 0.03 * proximal);
  ASSERT_TRUE(r.registered);
  EXPECT_LT(r.registration.rms_residual, 1e-12);
  EXPECT_LT((r.segment.com - (ph.truth.com - Eigen::Vector3d(0, 0, 0.4))).norm(), 0.5e-3);
  EXPECT_LT((r.segment.inertia_com - ph.truth.inertia).norm(), 0.005 * ph.truth.inertia.norm());

  const nlohmann::json j = nlohmann::json::parse(to_json(s));
  const auto& g = j["segments"][0];
  for (const char* key :
       {"mass_kg", "volume_m3", "com_scanner_m", "inertia_com_scanner_kgm2", "principal_moments_kgm2", "principal_axes",
        "registration", "com_segment_m", "inertia_com_segment_kgm2", "tissues", "mass_profile"})
    EXPECT_TRUE(g.contains(key)) << key;
  EXPECT_DOUBLE_EQ(g["mass_kg"].get<double>(), r.scanner.mass);
  EXPECT_EQ(g["inertia_com_scanner_kgm2"].size(), 3u);
  const std::string csv = to_csv(s);
  EXPECT_EQ(csv.rfind("segment,voxels,volume_m3,mass_kg", 0), 0u);
  EXPECT_NE(csv.find("\nthigh_r,"), std::string::npos);

  Model model = fullbody_template();
  const double total_before = model.total_mass();
  const int body = model.segments[model.segment_index("thigh_r")].body;
  const double thigh_before = model.I[body].m;
  std::vector<SegmentResult> results = s.segments;
  SegmentResult unregistered = r;
  unregistered.name = "shank_r";
  unregistered.registered = false;
  results.push_back(unregistered);
  SegmentResult stranger = r;
  stranger.name = "tail";
  results.push_back(stranger);
  Model kept = model;  // the same merge with the default total_mass = keep, below
  MergeOptions scan;
  scan.total_mass = TotalMass::Scan;
  const MergeReport rep = merge_mri_inertia(model, results, scan);
  EXPECT_EQ(rep.replaced(), 1);
  EXPECT_EQ(rep.rescale_factor, 1.0);
  ASSERT_EQ(rep.unmatched.size(), 1u);
  EXPECT_EQ(rep.unmatched[0], "tail");
  for (const auto& row : rep.segments) {
    if (row.segment == "thigh_r") {
      EXPECT_EQ(row.source, "mri");
      EXPECT_NEAR(row.mass_before, thigh_before, 1e-12);
      EXPECT_NEAR(row.mass_after, r.segment.mass, 1e-12);
      EXPECT_NEAR(row.mass_change(), r.segment.mass - thigh_before, 1e-12);
      EXPECT_GT(row.inertia_change(), 0);
    } else {
      EXPECT_EQ(row.source, "model") << row.segment;
      EXPECT_EQ(row.mass_change(), 0.0) << row.segment;
      if (row.segment == "shank_r") {
        EXPECT_NE(row.note.find("not registered"), std::string::npos);
      }
    }
  }
  EXPECT_NEAR(model.I[body].m, r.segment.mass, 1e-12);
  EXPECT_LT((model.I[body].com() - r.segment.com).norm(), 1e-12);
  EXPECT_LT((model.I[body].inertia_about_com() - r.segment.inertia_com).norm(), 1e-12);
  EXPECT_NEAR(model.total_mass(), total_before - thigh_before + r.segment.mass, 1e-9);
  EXPECT_NE(merge_csv(rep).find("thigh_r,mri,"), std::string::npos);

  // Keep (the default): the scanned thigh as before, every other segment
  // scaled by one factor so the model still weighs what it weighed.
  const MergeReport keep = merge_mri_inertia(kept, results);
  EXPECT_NEAR(kept.total_mass(), total_before, 1e-9 * total_before);
  EXPECT_NEAR(keep.total_before, total_before, 1e-9);
  EXPECT_NEAR(keep.total_after, total_before, 1e-9 * total_before);
  const double f = (total_before - r.segment.mass) / (total_before - thigh_before);
  EXPECT_NEAR(keep.rescale_factor, f, 1e-12);
  EXPECT_NEAR(kept.I[body].m, r.segment.mass, 1e-12);
  const int shank = kept.segments[kept.segment_index("shank_r")].body;
  EXPECT_NEAR(kept.I[shank].m, f * fullbody_template().I[shank].m, 1e-12);
  EXPECT_LT((kept.I[shank].com() - fullbody_template().I[shank].com()).norm(), 1e-12);  // COM unchanged
  for (const auto& row : keep.segments)
    if (row.source == "model") EXPECT_NE(row.note.find("rescaled to keep the total mass"), std::string::npos);
  EXPECT_EQ(parse_total_mass("scan", "x"), TotalMass::Scan);
  EXPECT_THROW(parse_total_mass("kept", "mri.total_mass"), bodytwin::InputError);

  // Landmarks given as marker names need the model, and the marker must be on the segment.
  LabelMap by_marker = frustum_map();
  by_marker.landmarks["thigh_r"] = {Landmark{Eigen::Vector3d::Zero(), false, Eigen::Vector3d::Zero(), "RKNE"},
                                    Landmark{Eigen::Vector3d::UnitX(), false, Eigen::Vector3d::Zero(), "RTHI"},
                                    Landmark{Eigen::Vector3d::UnitY(), false, Eigen::Vector3d::Zero(), "RASI"}};
  LabelVolume v2 = v;
  EXPECT_THROW(compute_mri_inertia(v2, by_marker, opt), InputError);
  try {
    compute_mri_inertia(v2, by_marker, opt, &model);
    ADD_FAILURE() << "marker on another segment accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not on segment 'thigh_r'"), std::string::npos) << e.what();
  }
}

// Wrong units are refused, not merged: landmarks in mm where metres are
// expected (the registration residual), voxels 1000 times too large (the
// spacing), and a segment heavier than a body segment can be. Each message
// names the file and the likely cause.
TEST(MriPipeline, ImplausibleUnitsAreRefusedWithTheCause) {
  const test::Phantom ph = test::two_tissue_frustum(0.05, 0.035, 0.25, 0.01, 1050, 1920);
  const LabelVolume v = test::voxelize(ph, 4e-3);
  const auto error_of = [](LabelVolume vol, const LabelMap& map, const MriInertiaOptions& opt) {
    try {
      compute_mri_inertia(vol, map, opt);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto with_landmarks = [](double scanner_unit, bool swap) {
    LabelMap map = frustum_map();
    std::vector<Eigen::Vector3d> q{{0, 0, 0}, {0.05, 0, 0}, {0, 0.04, 0.25}, {-0.03, 0.01, 0.1}};
    for (std::size_t i = 0; i < q.size(); ++i) {
      Landmark l;
      l.scanner = (test::phantom_rotation() * q[i] + test::phantom_offset()) * scanner_unit;
      l.model = q[swap && i < 2 ? 1 - i : i];
      l.has_model_point = true;
      map.landmarks["thigh_r"].push_back(l);
    }
    return map;
  };
  const MriInertiaOptions opt;
  const std::string mm = error_of(v, with_landmarks(1000, false), opt);
  EXPECT_NE(mm.find("map.yaml: landmarks/thigh_r: rigid registration RMS residual "), std::string::npos) << mm;
  EXPECT_NE(mm.find(" mm exceeds 20 mm; the scanner points spread 1000 times as far as the model points"),
            std::string::npos)
      << mm;
  const std::string swapped = error_of(v, with_landmarks(1, true), opt);
  EXPECT_NE(swapped.find("exceeds 20 mm; check that each scanner_m point pairs with the same model_m point"),
            std::string::npos)
      << swapped;
  EXPECT_EQ(error_of(v, with_landmarks(1, false), opt), "accepted");  // the same landmarks in metres register

  LabelVolume metres_as_mm = v;  // 4 mm voxels read as 4 m
  metres_as_mm.source = "seg.nii";
  metres_as_mm.index_to_scanner.topLeftCorner<3, 3>() *= 1000;
  EXPECT_EQ(error_of(metres_as_mm, frustum_map(), opt),
            "seg.nii: voxel spacing 4000 x 4000 x 4000 mm is outside 0.01-20 mm, which no body scan has; check the "
            "header's pixdim and units (or --spacing-mm)");
  MriInertiaOptions light = opt;
  light.max_segment_mass = 1.0;  // the frustum weighs ~1.5 kg
  const std::string heavy = error_of(v, frustum_map(), light);
  EXPECT_NE(heavy.find(": segment thigh_r weighs 1.5"), std::string::npos) << heavy;
  EXPECT_NE(heavy.find("kg (over 1 kg, more than any body segment); check the voxel spacing"), std::string::npos)
      << heavy;
}

}  // namespace
}  // namespace bodytwin::mri
