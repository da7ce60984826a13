#pragma once
/// \file
/// The MRI-inertia pipeline: label volume -> clean-up -> per-segment point
/// clouds -> outlier removal -> exact voxel mass properties (scanner frame) ->
/// PCL cross-check -> registration to the model segment frame (when landmarks
/// are given), plus the JSON and CSV reports.
///
/// Frames: "scanner" is the volume's frame (NIfTI world, metres); "segment" is
/// the model body frame of the segment reached by the landmark fit
/// p_segment = R·p_scanner + t. Units: kg, m, m³, kg·m².

#include <string>
#include <vector>

#include "calib/mri/cleanup.hpp"
#include "calib/mri/label_map.hpp"
#include "calib/mri/segment_clouds.hpp"
#include "calib/mri/voxel_inertia.hpp"
#include "core/progress.hpp"
#include "model/model.hpp"

namespace bodytwin::mri {

struct MriInertiaOptions {
  bool clean = true;  ///< run the slice-wise clean-up first (cleanup.hpp)
  CleanupOptions cleanup;
  CloudOptions cloud;  ///< outlier removal and PCL cross-check
  Progress progress;   ///< one line per stage ("[0.42 s] clean-up removed ..."); empty: none
  // Plausibility limits. A value beyond one means wrong units or mismatched
  // landmarks, not a person: compute_mri_inertia throws InputError naming the file.
  /// [m] Voxel spacing range: MRI and CT of the body use 0.1-10 mm; 0.01-20 mm
  /// leaves room for thin micro-CT and thick slices, and refuses a factor of
  /// 1000 either way (a header in metres read as mm, or the reverse).
  double min_voxel_spacing = 1e-5, max_voxel_spacing = 0.02;
  /// [m] Largest landmark registration RMS residual. Picking a bony landmark on
  /// MRI and on the body is repeatable to a few mm; 20 mm still accepts
  /// soft-tissue landmarks, and refuses landmarks in mm given as m.
  double max_registration_rms = 0.02;
  /// [kg] Heaviest plausible segment: the trunk is ~43 % of body mass (De Leva
  /// 1996), so 200 kg covers a person of 450 kg.
  double max_segment_mass = 200;
  /// Empty if valid, else a message naming the field.
  std::string validate() const;
};

struct TissueMass {
  std::string tissue;
  std::size_t voxels = 0;
  double mass = 0;  ///< [kg]
};

struct SegmentResult {
  std::string name;
  std::vector<std::int32_t> labels;
  std::vector<TissueMass> tissues;
  InertialProperties scanner;  ///< scanner frame
  std::size_t outliers_removed = 0;
  PclCrossCheck pcl;
  bool registered = false;     ///< landmarks gave a fit
  RigidFit registration;       ///< scanner -> segment frame
  InertialProperties segment;  ///< segment frame (valid when registered)
  /// Linear mass density along the first principal axis (the long axis of a
  /// limb segment): bin centres measured from the COM along that axis [m] and
  /// mass per unit length [kg/m]; bins of about 1/60 of the extent (at least
  /// one voxel edge).
  std::vector<double> profile_position, profile_density;
};

struct MriInertiaSummary {
  std::vector<SegmentResult> segments;
  CleanupReport cleanup;
  std::vector<std::string> warnings;
  std::string volume_source, map_source;
  double seconds = 0;  ///< wall time of compute_mri_inertia
};

/// Runs the pipeline on `volume` (cleaned in place when options.clean).
/// `model` (optional) resolves landmarks given as marker names: the marker
/// must sit on the body of the model segment of the same name. Throws
/// InputError for invalid options, empty segments and bad landmarks.
MriInertiaSummary compute_mri_inertia(LabelVolume& volume, const LabelMap& map, const MriInertiaOptions& options,
                                      const Model* model = nullptr);

/// JSON report: {"volume", "label_map", "cleanup": [...], "segments": [{"name",
/// "labels", "voxels", "volume_m3", "mass_kg", "com_scanner_m",
/// "inertia_com_scanner_kgm2" (3×3 rows), "principal_moments_kgm2" (ascending),
/// "principal_axes" (3 unit vectors, one per moment), "tissues", "outliers_removed",
/// "mass_profile" {position_m, density_kg_per_m},
/// "pcl_cross_check", and when registered "registration" {rms_m, max_m, points,
/// R, t_m}, "com_segment_m", "inertia_com_segment_kgm2"}], "warnings"}.
std::string to_json(const MriInertiaSummary& summary);

/// CSV report, one row per segment: segment, voxels, volume_m3, mass_kg, com_x_m,
/// com_y_m, com_z_m, Ixx..Iyz (scanner, about the COM) [kg·m²], I1..I3
/// (principal, ascending), registration_rms_m (empty if not registered).
std::string to_csv(const MriInertiaSummary& summary);

}  // namespace bodytwin::mri
