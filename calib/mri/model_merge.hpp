#pragma once
/// \file
/// Merging MRI segment inertia into a model: for every model segment the scan
/// covers (a registered MRI segment of the same name), the MRI mass, COM and
/// inertia replace the body's own inertia; the table records, per model
/// segment, where its values now come from and how much they changed.
///
/// The scan covers only part of the body, so replacing segments changes the
/// model's total mass (a pelvis of 3.7 kg from the scan for De Leva's 6.7 kg
/// leaves a 60 kg person's model at 57 kg). By default the total is kept:
/// the segments the scan does not cover are scaled by one factor (mass and
/// inertia, COM unchanged) so the model still weighs what it weighed before,
/// the person's measured mass; the factor is reported.

#include <string>
#include <vector>

#include "calib/mri/mri_inertia.hpp"
#include "model/model.hpp"

namespace bodytwin::mri {

struct SegmentMerge {
  std::string segment;
  std::string source;                      ///< "mri" (replaced) or "model" (kept: not in the scan or not registered)
  std::string note;                        ///< why a segment was kept, or what else changed
  double mass_before = 0, mass_after = 0;  ///< [kg]
  Eigen::Vector3d com_before = Eigen::Vector3d::Zero();  ///< [m, body frame]
  Eigen::Vector3d com_after = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia_before = Eigen::Matrix3d::Zero();  ///< about the COM, body frame [kg·m²]
  Eigen::Matrix3d inertia_after = Eigen::Matrix3d::Zero();
  double mass_change() const { return mass_after - mass_before; }
  double com_shift() const { return (com_after - com_before).norm(); }
  /// ‖I_after - I_before‖_F / ‖I_before‖_F (0 if the body had no inertia).
  double inertia_change() const;
};

enum class TotalMass {
  Keep,  ///< the uncovered segments are rescaled so the total mass stays (default)
  Scan,  ///< the total becomes what the scanned and the kept segments add up to
};
/// "keep" or "scan"; throws InputError naming `where` otherwise.
TotalMass parse_total_mass(const std::string& name, const std::string& where);
const char* to_string(TotalMass t);

struct MergeOptions {
  TotalMass total_mass = TotalMass::Keep;
  /// Warn when a scanned segment's mass differs from the model's own (the
  /// regression's) by more than this fraction. Default 0.3.
  double regression_warning = 0.3;
  /// Keep: a rescale factor outside [1/max_rescale, max_rescale] is refused
  /// (the scan, its densities or its units are then implausible). Default 2.
  double max_rescale = 2.0;
};

struct MergeReport {
  std::vector<SegmentMerge> segments;  ///< one row per model segment, model order
  std::vector<std::string> unmatched;  ///< MRI segments with no model segment of that name
  TotalMass total_mass = TotalMass::Keep;
  double total_before = 0, total_after = 0;  ///< [kg]
  double rescale_factor = 1;                 ///< applied to the uncovered segments (Keep), else 1
  std::vector<std::string> warnings;         ///< scanned segments far from their regression mass, one line each
  int replaced() const;
};

/// Replaces the inertia of the covered segments of `model` (see file comment),
/// rescales the others as options.total_mass says, and calls
/// model.update_inertias(). Fixed frames hanging from a replaced body that
/// carry mass are set to massless, since the scan already contains that
/// tissue (noted in the row). Throws InputError for an implausible rescale
/// factor and ModelError if the result is not a valid model.
MergeReport merge_mri_inertia(Model& model, const std::vector<SegmentResult>& mri, const MergeOptions& options = {});

/// The merge table as CSV: segment, source, mass_before_kg, mass_after_kg,
/// mass_change_kg, com_shift_m, inertia_change_rel, note.
std::string merge_csv(const MergeReport& report);

}  // namespace bodytwin::mri
