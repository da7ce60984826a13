#pragma once
/// \file
/// The label map: which segment and tissue each label of a segmentation is,
/// tissue densities, optional cutting planes and registration landmarks.
///
/// YAML format (units: kg/m³ and metres, scanner frame):
/// \code
/// labels:                       # required: LABEL: {segment: NAME, tissue: NAME}
///   88: {segment: femur_l, tissue: whole_bone}
///   90: {segment: pelvis, tissue: whole_bone}
/// densities: {whole_bone: 1350}  # optional overrides / additions [kg/m³]
/// cuts:                         # optional, applied in order
///   - {segment: leg_r, point_m: [0.1, 0.0, 0.45], normal: [0, 0, 1],
///      positive: thigh_r, negative: shank_r}
/// landmarks:                    # optional: >= 3 per segment for registration
///   thigh_r:
///     - {scanner_m: [0.10, 0.02, 0.80], model_m: [0, 0, 0]}  # point in the segment's body frame
///     - {scanner_m: [0.11, 0.05, 0.41], marker: RKNE}        # or a model marker on that body
/// \endcode
/// Several labels may form one segment (cortical bone + marrow + muscle of a
/// thigh). A cut sends the voxels of `segment` with (p - point)·normal > 0 to
/// `positive`, the others to `negative` (e.g. a continuous leg label split at
/// the knee centre).

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace bodytwin::mri {

struct LabelEntry {
  std::string segment;
  std::string tissue;
};

struct SegmentCut {
  std::string segment;                                ///< segment whose voxels are split
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< a point of the plane [m, scanner]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< plane normal (any length > 0)
  std::string positive, negative;                     ///< segments receiving the two sides
};

/// One scanner/model point correspondence for registering a segment.
struct Landmark {
  Eigen::Vector3d scanner = Eigen::Vector3d::Zero();  ///< [m, scanner frame]
  bool has_model_point = false;
  Eigen::Vector3d model = Eigen::Vector3d::Zero();  ///< [m, segment body frame] when has_model_point
  std::string marker;                               ///< else a model marker name
};

struct LabelMap {
  std::map<std::int32_t, LabelEntry> labels;
  std::map<std::string, double> densities;  ///< tissue -> density [kg/m³]: defaults plus the file's overrides
  std::vector<SegmentCut> cuts;
  std::map<std::string, std::vector<Landmark>> landmarks;  ///< segment -> correspondences
  std::string source;

  /// Density of `tissue` [kg/m³]; throws InputError naming the known tissues.
  double density(const std::string& tissue) const;
};

/// Dense lookup label -> position of the label in LabelMap::labels (ascending
/// label order), -1 for unmapped labels; for per-voxel loops.
class LabelIndex {
 public:
  explicit LabelIndex(const LabelMap& map);
  int operator()(std::int32_t label) const {
    if (label >= 0 && static_cast<std::size_t>(label) < dense_.size()) return dense_[label];
    const auto it = sparse_.find(label);
    return it == sparse_.end() ? -1 : it->second;
  }
  int size() const { return size_; }

 private:
  std::vector<int> dense_;
  std::map<std::int32_t, int> sparse_;
  int size_ = 0;
};

/// Literature tissue densities [kg/m³] used unless a map overrides them (sources in label_map.cpp).
const std::map<std::string, double>& default_tissue_densities();

/// Parses label-map YAML; `source` names it in errors. Throws ParseError
/// ("<source>: <section/key> (line N): ...") for missing or malformed entries,
/// unknown tissues and non-positive densities.
LabelMap parse_label_map(const std::string& yaml, const std::string& source);
LabelMap load_label_map(const std::string& path);

}  // namespace bodytwin::mri
