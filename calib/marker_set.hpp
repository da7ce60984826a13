#pragma once
/// \file
/// Marker sets: which recorded marker is which anatomical landmark, and which
/// markers ride on each segment of the 39-DoF body (a segment's *cluster*,
/// used to track its pose and placed on it in the scaled model).
///
/// A marker-set file is YAML (see data/marker_sets/plug_in_gait.yaml):
///
///     marker_set:
///       name: plug_in_gait
///       description: Vicon Plug-in Gait full body
///       landmarks:              # landmark id -> marker name (ids: landmark_ids())
///         asis_l: LASI
///         hip_center_l: LHJC    # virtual joint-centre markers are landmarks too
///       segments:               # segment -> markers on it (names: fullbody_segment_names())
///         pelvis: [LASI, RASI, LPSI, RPSI]
///
/// A subject file may hold the same map inline under its own `marker_set:` key.
/// A set may start from another file and adjust it:
///
///     marker_set:
///       extends: ../marker_sets/plug_in_gait.yaml   # relative to this file
///       exclude: [LFIN, RFIN]            # markers not recorded: dropped everywhere
///       landmarks: {knee_medial_l: LKNEin}          # added or replaced
///       segments: {thigh_l: [LF01, LF02, LF03]}     # appended to the segment's list
/// Every problem is reported with the YAML field it comes from, e.g.
/// "plug_in_gait.yaml: marker_set.landmarks.asis_x: unknown landmark ...".

#include <map>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace bodytwin::calib {

/// One anatomical landmark the scaler understands.
struct LandmarkInfo {
  std::string id;           ///< e.g. "knee_lateral_l"
  std::string segment;      ///< segment it belongs to, e.g. "thigh_l" (virtual joint centres: the distal segment)
  std::string description;  ///< e.g. "lateral femoral epicondyle"
};

/// Every landmark id (both sides where paired), in a fixed order.
const std::vector<LandmarkInfo>& landmark_ids();
/// The landmark `id`, or nullptr.
const LandmarkInfo* find_landmark(const std::string& id);

struct MarkerSet {
  std::string name;
  std::string description;
  std::map<std::string, std::string> landmarks;              ///< landmark id -> marker name
  std::map<std::string, std::vector<std::string>> segments;  ///< segment -> its markers (the cluster)

  /// "file: marker_set" — prefix of field names in messages (file that defined the set).
  std::string where = "marker_set";

  /// Field path of a landmark / of a segment's list, for messages.
  std::string landmark_field(const std::string& id) const { return where + ".landmarks." + id; }
  std::string segment_field(const std::string& segment) const { return where + ".segments." + segment; }

  /// Marker name of landmark `id`, or "" if the set does not define it.
  std::string marker_of(const std::string& id) const;
  /// Segment a marker rides on (from `segments`), or "" if it is on none.
  std::string segment_of(const std::string& marker) const;
  /// Every marker named anywhere in the set (landmarks and segments), sorted, unique.
  std::vector<std::string> all_markers() const;
};

/// Parses the map under a `marker_set` key. `where` is "file: marker_set" (or
/// "file: marker_set" of the subject file for an inline set); `base_dir`
/// resolves `extends`. Throws InputError naming the field: unknown keys,
/// landmark ids or segment names, a marker on two segments, non-string entries.
MarkerSet parse_marker_set(const YAML::Node& node, const std::string& where, const std::string& base_dir = ".");

/// Reads a marker-set file (top-level key `marker_set`).
MarkerSet load_marker_set(const std::string& path);

}  // namespace bodytwin::calib
