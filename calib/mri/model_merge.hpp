#pragma once
/// \file
/// Merging MRI segment inertia into a model: for every model segment the scan
/// covers (a registered MRI segment of the same name), the MRI mass, COM and
/// inertia replace the body's own inertia; the table records, per model
/// segment, where its values now come from and how much they changed.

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

struct MergeReport {
  std::vector<SegmentMerge> segments;  ///< one row per model segment, model order
  std::vector<std::string> unmatched;  ///< MRI segments with no model segment of that name
  int replaced() const;
};

/// Replaces the inertia of the covered segments of `model` (see file comment)
/// and calls model.update_inertias(). Fixed frames hanging from a replaced
/// body that carry mass are set to massless, since the scan already contains
/// that tissue (noted in the row). Throws ModelError if the result is not a
/// valid model.
MergeReport merge_mri_inertia(Model& model, const std::vector<SegmentResult>& mri);

/// The merge table as CSV: segment, source, mass_before_kg, mass_after_kg,
/// mass_change_kg, com_shift_m, inertia_change_rel, note.
std::string merge_csv(const MergeReport& report);

}  // namespace bodytwin::mri
