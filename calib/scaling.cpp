#include "calib/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin::calib {

namespace {

using V3 = Eigen::Vector3d;
const char* const kSfx[2] = {"_l", "_r"};

std::string num(double v, int precision = 4) { return format_significant(v, precision); }

V3 unit(const V3& v) { return v / v.norm(); }
/// The part of v orthogonal to the unit vector u.
V3 reject(const V3& v, const V3& u) { return v - v.dot(u) * u; }

/// A segment frame in the static trial: x_lab = o + R·x_segment.
struct StaticFrame {
  V3 o = V3::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
};

/// Frame with z from `distal` to `proximal`, y the pelvis y made orthogonal, origin at `origin`.
StaticFrame limb_frame(const V3& origin, const V3& proximal, const V3& distal, const V3& y_pelvis) {
  StaticFrame f;
  const V3 z = unit(proximal - distal), y = unit(reject(y_pelvis, z));
  f.o = origin;
  f.R.col(0) = y.cross(z);
  f.R.col(1) = y;
  f.R.col(2) = z;
  return f;
}

class Scaler {
 public:
  Scaler(const SubjectDescription& s, const StaticMarkers& mk, const std::map<std::string, KnownJointCentre>& known,
         const ScalingOptions& o)
      : s_(s), mk_(mk), known_(known), o_(o), ms_(s.marker_set), H_(s.stature_m) {
    generic_ = generic_dimensions(s.stature_m, s.mass_kg, s.sex);
    const auto ref = deleva1996_reference(s.sex);
    k_ = H_ / ref.stature_m;
    out_.stature_factor = k_;
    out_.mass_factor = s.mass_kg / ref.mass_kg;
  }

  ScaledSubject run();

 private:
  // The steps of run(), in order; each reads what the earlier ones set.
  void collect_landmarks();
  void pelvis_and_hips();
  void trunk();
  void head();
  void arms();
  void legs();
  void neck_and_model();
  void place_markers();
  void need(const std::string& id, const std::string& why) const;

  V3 marker(const std::string& name, const std::string& field) const {
    auto it = mk_.find(name);
    if (it == mk_.end()) {
      std::string have;
      int n = 0;
      for (const auto& kv : mk_) have += (n++ ? ", " : "") + kv.first;
      throw InputError(field + ": marker '" + name + "' is not in the static trial " + s_.static_trial.file +
                       " (it has " + std::to_string(mk_.size()) + " markers: " + have + ")");
    }
    if (!it->second.allFinite())
      throw InputError(field + ": marker '" + name + "' is never visible in the static frames of " +
                       s_.static_trial.file + "; choose other static_trial.frames or remove it from the marker set");
    return it->second;
  }
  bool has(const std::string& id) const { return lm_.count(id) > 0; }
  const V3& at(const std::string& id) const { return lm_.at(id); }
  double deleva_length(const std::string& seg, const std::string& endpoints = "") const {
    return deleva1996_row(s_.sex, seg, endpoints).length_mm / 1000.0;
  }

  /// Records a length: `measured` (with its source) or the stature default.
  double length(const std::string& name, std::optional<double> measured, const std::string& source, double reference,
                double stature_default) {
    LengthReport r{name,      stature_default,
                   reference, stature_default,
                   false,     "default: stature-proportional (" + num(reference) + " m x " + num(k_) + ")"};
    if (measured) {
      // A "measured" length far from the default means mislabelled or mis-assigned markers.
      if (*measured > 0.25 * stature_default && *measured < 4 * stature_default) {
        r.value = *measured;
        r.measured = true;
        r.source = source;
      } else {
        out_.warnings.push_back(name + ": measured " + num(*measured) + " m (" + source + ") is implausible next to " +
                                "the stature default " + num(stature_default) + " m; using the default");
      }
    }
    out_.lengths.push_back(r);
    return r.value;
  }

  /// Joint centre: known (functional) > virtual marker > the given estimate.
  std::optional<V3> center(const std::string& joint, std::optional<V3> estimate, const std::string& estimate_source) {
    const std::string side = joint.substr(joint.size() - 2), base = joint.substr(0, joint.size() - 2);
    const std::string virt = base + "_center" + side;
    JointCentreReport r{joint, V3::Zero(), ""};
    if (estimate) {
      r.has_regression = true;
      r.regression_lab = *estimate;
      r.regression_source = estimate_source;
    }
    if (auto it = known_.find(joint); it != known_.end()) {
      r.lab = it->second.lab;
      r.source = it->second.source;
    } else if (has(virt)) {
      r.lab = at(virt);
      r.source = "virtual marker " + ms_.marker_of(virt) + " (" + virt + ")";
    } else if (estimate) {
      r.lab = *estimate;
      r.source = estimate_source;
    } else {
      return std::nullopt;
    }
    out_.joint_centres.push_back(r);
    return r.lab;
  }

  /// Centre of a hinge-like joint from its lateral/medial markers (see the
  /// header). `proximal` is the joint centre above (hip for the knee), which
  /// fixes the segment axis the medial offset must be perpendicular to.
  std::optional<V3> condyle_center(const std::string& joint, const std::string& lm, int side,
                                   const std::optional<V3>& proximal, double width, const std::string& width_source) {
    const std::string lat = lm + "_lateral" + kSfx[side], med = lm + "_medial" + kSfx[side];
    if (has(lat) && has(med))
      return center(joint, 0.5 * (at(lat) + at(med)),
                    "mid-point of " + ms_.marker_of(lat) + " and " + ms_.marker_of(med));
    if (has(lat)) {
      const double offset = 0.5 * (width + s_.measurements.marker_diameter);
      const V3 medial0 = -(side == 0 ? 1.0 : -1.0) * y_;
      V3 c = at(lat) + offset * medial0;
      // The offset is perpendicular to the segment axis, which itself runs to
      // the centre: a few fixed-point steps (converged to < 1e-9 m in 4).
      for (int it = 0; proximal && it < 6; ++it) c = at(lat) + offset * unit(reject(medial0, unit(*proximal - c)));
      return center(joint, c,
                    ms_.marker_of(lat) + " moved medially by (" + width_source + " " + num(width) +
                        " m + marker diameter " + num(s_.measurements.marker_diameter) + " m) / 2");
    }
    return center(joint, std::nullopt, "");
  }

  double joint_width(const std::array<std::optional<double>, 2>& measured, int side, double ratio, const char* what,
                     std::string& source) const {
    if (measured[side]) {
      source = std::string("measured ") + what;
      return *measured[side];
    }
    source = std::string("default ") + what + " " + num(ratio) + " x stature";
    return ratio * H_;
  }

  const SubjectDescription& s_;
  const StaticMarkers& mk_;
  const std::map<std::string, KnownJointCentre>& known_;
  const ScalingOptions& o_;
  const MarkerSet& ms_;
  const double H_;
  double k_ = 1;
  FullBodyDimensions generic_;
  std::map<std::string, V3> lm_;  // landmark id -> static position
  V3 y_ = V3::UnitY();            // pelvis right-to-left axis (lab)
  V3 zh_ = V3::UnitZ();           // pelvis up axis (lab), from the ASIS/PSIS markers
  ScaledSubject out_;

  // Set by the steps, in this order (lab frame, m).
  std::array<V3, 2> hjc_;  // hip joint centres
  V3 midh_ = V3::Zero();   // mid-hip
  V3 z_ = V3::UnitZ();     // trunk axis
  StaticFrame pelvis_{V3::Zero(), Eigen::Matrix3d::Identity()};
  FullBodyDimensions d_;        // the dimensions being measured
  double supr_level_ = 0;       // suprasternale level above mid-hip along z_
  std::optional<double> neck_;  // measured neck length
  StaticFrame upper_frame_{V3::Zero(), Eigen::Matrix3d::Identity()};
  std::array<std::optional<V3>, 2> sjc_, ejc_, wjc_, kjc_, ajc_;  // shoulder ... ankle centres
  std::array<V3, 2> hip_local_;                                   // hip centres in the pelvis frame
};

void Scaler::need(const std::string& id, const std::string& why) const {
  if (!has(id))
    throw InputError(ms_.where + ".landmarks: missing landmark '" + id + "' (" + why + "); add '" + id +
                     ": <marker name>'");
}

// Every marker the set names must be in the static trial.
void Scaler::collect_landmarks() {
  for (const auto& [id, m] : ms_.landmarks) lm_[id] = marker(m, ms_.landmark_field(id));
  for (const auto& [seg, list] : ms_.segments)
    for (size_t i = 0; i < list.size(); ++i) marker(list[i], ms_.segment_field(seg) + "[" + std::to_string(i) + "]");
}

// Pelvis frame and hip centres (Harrington et al. 2007).
void Scaler::pelvis_and_hips() {
  need("asis_l", "the pelvis frame needs both ASIS");
  need("asis_r", "the pelvis frame needs both ASIS");
  V3 mid_psis = V3::Zero();
  if (has("psis_l") && has("psis_r"))
    mid_psis = 0.5 * (at("psis_l") + at("psis_r"));
  else if (has("sacrum"))
    mid_psis = at("sacrum");
  else
    need("psis_l", "the pelvis frame needs psis_l and psis_r, or sacrum");
  const V3 mid_asis = 0.5 * (at("asis_l") + at("asis_r"));
  const double PW = (at("asis_l") - at("asis_r")).norm(), PD = (mid_asis - mid_psis).norm();
  if (!(PW > 0.05 && PD > 0.02))
    throw InputError(ms_.where + ".landmarks: the ASIS/PSIS markers are " + num(PW) + " m apart / " + num(PD) +
                     " m deep, not a pelvis (check the asis_l, asis_r, psis_l, psis_r marker names)");
  y_ = unit(at("asis_l") - at("asis_r"));
  const V3 xh = unit(reject(mid_asis - mid_psis, y_));
  zh_ = xh.cross(y_);
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    // Harrington et al. 2007, single-variable equations, mm -> m.
    const V3 est =
        mid_asis + xh * (-0.24 * PD - 0.0099) + zh_ * (-0.30 * PW - 0.0109) + y_ * side * (0.33 * PW + 0.0073);
    hjc_[s] = *center(std::string("hip") + kSfx[s], est,
                      "Harrington 2007 regression (PW " + num(PW) + " m, PD " + num(PD) + " m)");
  }
  midh_ = 0.5 * (hjc_[0] + hjc_[1]);
}

// Trunk axis, pelvis segment frame and the three trunk segments.
void Scaler::trunk() {
  std::optional<V3> top;
  if (has("c7") && has("suprasternale"))
    top = 0.5 * (at("c7") + at("suprasternale"));
  else if (has("suprasternale"))
    top = at("suprasternale");
  else if (has("c7"))
    top = at("c7");
  z_ = top ? unit(reject(*top - midh_, y_)) : zh_;
  pelvis_ = {midh_, Eigen::Matrix3d::Identity()};
  pelvis_.R.col(0) = y_.cross(z_);
  pelvis_.R.col(1) = y_;
  pelvis_.R.col(2) = z_;

  d_ = generic_;
  d_.deleva_endpoints["shank"] = "KJC-AJC";  // the model's shank runs between joint centres
  const double Lt = deleva_length("trunk"), Lu = deleva_length("upper_trunk"), Lm = deleva_length("middle_trunk"),
               Ll = deleva_length("lower_trunk");
  std::optional<double> trunk, upper;
  std::string trunk_src;
  if (has("suprasternale")) {
    trunk = (at("suprasternale") - midh_).dot(z_);
    trunk_src = "suprasternale (" + ms_.marker_of("suprasternale") + ") to mid-hip along the trunk axis";
  } else if (has("c7")) {
    trunk = (at("c7") - midh_).dot(z_) * Lt / deleva_length("trunk", "CERV-MIDH");
    trunk_src = "C7 (" + ms_.marker_of("c7") + ") to mid-hip along the trunk axis x De Leva SUPR-MIDH/CERV-MIDH";
  }
  const double trunk_len = trunk ? *trunk : (Lu + Lm + Ll) * k_;
  if (trunk && has("suprasternale") && has("xiphoid")) upper = (at("suprasternale") - at("xiphoid")).dot(z_);
  d_.upper_trunk =
      length("upper_trunk", upper ? upper : (trunk ? std::optional<double>(trunk_len * Lu / Lt) : std::nullopt),
             upper ? "suprasternale to xiphoid along the trunk axis" : "measured trunk x De Leva SUPR-XYPH share", Lu,
             Lu * k_);
  const double rest = trunk_len - d_.upper_trunk;
  const std::string split = trunk_src + ", remainder split in De Leva's XYPH-OMPH : OMPH-MIDH ratio";
  d_.middle_trunk =
      length("middle_trunk", trunk ? std::optional<double>(rest * Lm / (Lm + Ll)) : std::nullopt, split, Lm, Lm * k_);
  d_.lower_trunk =
      length("lower_trunk", trunk ? std::optional<double>(rest * Ll / (Lm + Ll)) : std::nullopt, split, Ll, Ll * k_);
  supr_level_ = d_.lower_trunk + d_.middle_trunk + d_.upper_trunk;  // along z_ from MIDH
}

// Head (the neck closes the stature unless the head landmarks are there).
void Scaler::head() {
  std::optional<double> head;
  if (has("vertex") && has("mid_gonion")) {
    head = (at("vertex") - at("mid_gonion")).dot(z_);
    neck_ = (at("mid_gonion") - midh_).dot(z_) - supr_level_;
  }
  d_.head = length("head", head, "vertex to mid-gonion along the trunk axis", deleva_length("head"),
                   deleva_length("head") * k_);
}

// Shoulders, elbows, wrists and the arm segments.
void Scaler::arms() {
  upper_frame_ = {midh_ + z_ * (d_.lower_trunk + d_.middle_trunk), pelvis_.R};
  const double biacromial = has("acromion_l") && has("acromion_r") ? (at("acromion_l") - at("acromion_r")).norm()
                                                                   : 0.259 * H_;  // Winter's shoulder width
  for (int s = 0; s < 2; ++s) {
    const std::string x = kSfx[s], acr = "acromion" + x;
    sjc_[s] = center("shoulder" + x, has(acr) ? std::optional<V3>(at(acr) - z_ * 0.17 * biacromial) : std::nullopt,
                     "Rab 2002: " + (has(acr) ? ms_.marker_of(acr) : std::string()) +
                         " lowered by 0.17 x bi-acromial " + num(biacromial) + " m");
    std::string wsrc;
    const double ew = joint_width(s_.measurements.elbow_width, s, o_.elbow_width_ratio, "elbow width", wsrc);
    ejc_[s] = condyle_center("elbow" + x, "elbow", s, sjc_[s], ew, wsrc);
    if (has("wrist_radial" + x) && has("wrist_ulnar" + x))
      wjc_[s] =
          center("wrist" + x, 0.5 * (at("wrist_radial" + x) + at("wrist_ulnar" + x)),
                 "mid-point of " + ms_.marker_of("wrist_radial" + x) + " and " + ms_.marker_of("wrist_ulnar" + x));
    else
      wjc_[s] = center("wrist" + x, std::nullopt, "");
    auto dist = [](const std::optional<V3>& a, const std::optional<V3>& b) {
      return a && b ? std::optional<double>((*a - *b).norm()) : std::nullopt;
    };
    d_.upper_arm[s] = length("upper_arm" + x, dist(sjc_[s], ejc_[s]), "shoulder to elbow joint centre",
                             deleva_length("upper_arm"), generic_.upper_arm[s]);
    d_.forearm[s] = length("forearm" + x, dist(ejc_[s], wjc_[s]), "elbow to wrist joint centre",
                           deleva_length("forearm"), generic_.forearm[s]);
    std::optional<double> hand_len;
    if (wjc_[s] && has("hand_end" + x)) hand_len = (*wjc_[s] - at("hand_end" + x)).norm();
    d_.hand[s] =
        length("hand" + x, hand_len, "wrist joint centre to metacarpal head", deleva_length("hand"), generic_.hand[s]);
  }
  if (sjc_[0] || sjc_[1]) {
    std::array<V3, 2> c;
    for (int s = 0; s < 2; ++s)
      if (sjc_[s]) c[s] = upper_frame_.R.transpose() * (*sjc_[s] - upper_frame_.o);
    for (int s = 0; s < 2; ++s)
      if (!sjc_[s]) {
        c[s] = c[1 - s].cwiseProduct(V3(1, -1, 1));
        out_.warnings.push_back(std::string("shoulder") + kSfx[s] + ": no landmark; mirrored from the other side");
      }
    d_.shoulder_centres = c;
  }
}

// Knees, ankles, feet and the leg segments.
void Scaler::legs() {
  for (int s = 0; s < 2; ++s) {
    const std::string x = kSfx[s];
    std::string wsrc;
    const double kw = joint_width(s_.measurements.knee_width, s, o_.knee_width_ratio, "knee width", wsrc);
    kjc_[s] = condyle_center("knee" + x, "knee", s, hjc_[s], kw, wsrc);
    const double aw = joint_width(s_.measurements.ankle_width, s, o_.ankle_width_ratio, "ankle width", wsrc);
    ajc_[s] = condyle_center("ankle" + x, "ankle", s, kjc_[s], aw, wsrc);
    d_.thigh[s] = length("thigh" + x, kjc_[s] ? std::optional<double>((hjc_[s] - *kjc_[s]).norm()) : std::nullopt,
                         "hip to knee joint centre", deleva_length("thigh"), generic_.thigh[s]);
    d_.shank[s] =
        length("shank" + x, kjc_[s] && ajc_[s] ? std::optional<double>((*kjc_[s] - *ajc_[s]).norm()) : std::nullopt,
               "knee to ankle joint centre", deleva_length("shank", "KJC-AJC"), deleva_length("shank", "KJC-AJC") * k_);
    // Foot: heel and toe markers at one height above the sole (Plug-in-Gait
    // placement); the toe marker (2nd metatarsal head) assumed at 75 % of the
    // foot length and the marker line at 40 % of the ankle height above the
    // sole, as in the template's marker geometry.
    std::optional<double> foot_len, heel_off, ankle_h;
    std::string fsrc = "heel to toe tip along the foot";
    if (has("heel" + x) && (has("toe" + x) || has("toe_tip" + x))) {
      const V3 heel = at("heel" + x), toe = has("toe" + x) ? at("toe" + x) : at("toe_tip" + x);
      const V3 xf = unit(reject(toe - heel, y_)), yf = unit(reject(y_, xf)), zf = xf.cross(yf);
      if (has("toe_tip" + x)) {
        foot_len = (at("toe_tip" + x) - heel).dot(xf);
      } else {
        foot_len = (toe - heel).dot(xf) / 0.75;
        fsrc = "heel to 2nd metatarsal head / 0.75";
      }
      if (ajc_[s]) {
        heel_off = (*ajc_[s] - heel).dot(xf);
        ankle_h = (*ajc_[s] - heel).dot(zf) / 0.6;
      }
    }
    d_.foot_length[s] = length("foot" + x, foot_len, fsrc, deleva_length("foot"), generic_.foot_length[s]);
    d_.heel_offset[s] = length("heel_offset" + x, heel_off, "ankle joint centre ahead of the heel marker",
                               0.19 * deleva_length("foot"), generic_.heel_offset[s]);
    d_.ankle_height[s] = length("ankle_height" + x, ankle_h, "ankle joint centre above the heel-toe line / 0.6",
                                0.039 * deleva1996_reference(s_.sex).stature_m, generic_.ankle_height[s]);
  }
  for (int s = 0; s < 2; ++s) hip_local_[s] = pelvis_.R.transpose() * (hjc_[s] - midh_);
  d_.hip_centres = hip_local_;
  d_.hip_half_width = 0.5 * (hjc_[0] - hjc_[1]).norm();
}

// The neck closes the stature standing on the right leg, as the model stands.
void Scaler::neck_and_model() {
  const double below_neck = d_.ankle_height[1] + d_.shank[1] + d_.thigh[1] - hip_local_[1].z() + supr_level_;
  const double closing = H_ - below_neck - d_.head;
  const bool closes = closing > 0.3 * generic_.neck && closing < 3 * generic_.neck;
  if (!neck_ && !closes)
    out_.warnings.push_back("neck: closing the stature would give " + num(closing) +
                            " m; using the default (the model's stature will differ from subject.stature_m)");
  d_.neck = length("neck", neck_ ? neck_ : (closes ? std::optional<double>(closing) : std::nullopt),
                   neck_ ? "suprasternale level to mid-gonion along the trunk axis"
                         : "closes the stature (subject.stature_m minus the measured chain)",
                   generic_.neck / k_, generic_.neck);

  apply_deleva_inertia(d_);
  out_.model = build_fullbody_model(d_);
  out_.model.name = "bodytwin_" + s_.id;
}

// Static segment frames, and every marker placed on its segment.
void Scaler::place_markers() {
  std::map<std::string, StaticFrame> frames;
  frames["pelvis"] = pelvis_;
  frames["middle_trunk"] = {midh_ + z_ * d_.lower_trunk, pelvis_.R};
  frames["upper_trunk"] = upper_frame_;
  frames["head"] = {midh_ + z_ * supr_level_, pelvis_.R};
  for (int s = 0; s < 2; ++s) {
    const std::string x = kSfx[s];
    if (sjc_[s] && ejc_[s]) frames["upper_arm" + x] = limb_frame(*sjc_[s], *sjc_[s], *ejc_[s], y_);
    if (ejc_[s] && wjc_[s]) frames["forearm" + x] = limb_frame(*ejc_[s], *ejc_[s], *wjc_[s], y_);
    if (wjc_[s] && has("hand_end" + x)) frames["hand" + x] = limb_frame(*wjc_[s], *wjc_[s], at("hand_end" + x), y_);
    if (kjc_[s]) frames["thigh" + x] = limb_frame(hjc_[s], hjc_[s], *kjc_[s], y_);
    if (kjc_[s] && ajc_[s]) frames["shank" + x] = limb_frame(*kjc_[s], *kjc_[s], *ajc_[s], y_);
    if (ajc_[s] && has("heel" + x) && has("toe" + x)) {
      StaticFrame f;
      const V3 xf = unit(reject(at("toe" + x) - at("heel" + x), y_)), yf = unit(reject(y_, xf));
      f.o = *ajc_[s];
      f.R << xf, yf, xf.cross(yf);
      frames["foot" + x] = f;
    }
  }
  auto& mks = out_.model.markers;
  mks.erase(std::remove_if(mks.begin(), mks.end(),
                           [](const MarkerTpl<double>& m) {
                             return m.name.size() < 8 || m.name.compare(m.name.size() - 8, 8, "_CONTACT") != 0;
                           }),
            mks.end());
  for (const auto& [seg, list] : ms_.segments) {
    if (list.empty()) continue;  // every marker excluded
    auto f = frames.find(seg);
    if (f == frames.end()) {
      std::string names;
      for (const auto& m : list) names += (names.empty() ? "" : ", ") + m;
      out_.warnings.push_back("markers " + names + " on " + seg +
                              " not placed: the static trial lacks the joint centres that define its frame");
      continue;
    }
    const int body = out_.model.segments[out_.model.segment_index(seg)].body;
    for (const auto& m : list) {
      const V3 p = mk_.at(m), local = f->second.R.transpose() * (p - f->second.o);
      out_.model.add_marker(m, body, local);
      out_.markers.push_back({m, seg, local, p});
    }
  }
}

ScaledSubject Scaler::run() {
  collect_landmarks();
  pelvis_and_hips();
  trunk();
  head();
  arms();
  legs();
  neck_and_model();
  place_markers();
  out_.model.validate();
  out_.dims = d_;
  return out_;
}

const LengthReport* find_length(const ScaledSubject& out, const std::string& name) {
  for (const auto& l : out.lengths)
    if (l.name == name) return &l;
  return nullptr;
}

/// Segment table, default list and plausibility warnings.
void finish_report(const SubjectDescription& s, const ScalingOptions& o, ScaledSubject& out) {
  for (const char* seg_c : fullbody_segment_names()) {
    const std::string seg = seg_c;
    const std::string type = seg == "pelvis" ? "lower_trunk"
                             : (seg.back() == 'l' || seg.back() == 'r') && seg[seg.size() - 2] == '_'
                                 ? seg.substr(0, seg.size() - 2)
                                 : seg;
    const LengthReport* l = find_length(out, seg == "pelvis" ? "lower_trunk" : seg);
    auto ep = out.dims.deleva_endpoints.find(type);
    const DeLevaRow& row = deleva1996_row(s.sex, type, ep == out.dims.deleva_endpoints.end() ? "" : ep->second);
    SegmentReport r;
    r.segment = seg;
    r.length = l->value;
    r.length_source = l->source;
    r.length_measured = l->measured;
    r.deleva_row = type + " " + row.endpoints + " (" + to_string(s.sex) + ")";
    r.inertial = out.dims.inertial.at(seg);
    r.inertia_source = "De Leva 1996 Table 4, " + r.deleva_row + ": mass " + num(row.mass_pct) + " % of " +
                       num(s.mass_kg) + " kg (percentages normalised to 100 %), CM " + num(row.com_pct) +
                       " % and radii " + num(row.r_sag_pct) + "/" + num(row.r_trans_pct) + "/" + num(row.r_long_pct) +
                       " % of the " + (l->measured ? "measured" : "default") + " length";
    if (!l->measured) out.default_segments.push_back(seg);
    out.segments.push_back(r);
  }
  const double bmi = s.mass_kg / (s.stature_m * s.stature_m);
  if (bmi < o.bmi_min || bmi > o.bmi_max)
    out.warnings.push_back("subject: body-mass index " + num(bmi, 3) + " kg/m^2 is outside " + num(o.bmi_min) + "-" +
                           num(o.bmi_max) + "; check subject.mass_kg and subject.stature_m");
  for (const char* pair : {"upper_arm", "forearm", "hand", "thigh", "shank", "foot"}) {
    const LengthReport *a = find_length(out, std::string(pair) + "_l"), *b = find_length(out, std::string(pair) + "_r");
    if (!a || !b || !a->measured || !b->measured) continue;
    const double asym = std::abs(a->value - b->value) / (0.5 * (a->value + b->value));
    if (asym > o.max_asymmetry)
      out.warnings.push_back(std::string(pair) + ": left " + num(a->value) + " m and right " + num(b->value) +
                             " m differ by " + num(100 * asym, 3) + " % (> " + num(100 * o.max_asymmetry) +
                             " %); check the markers of both sides");
  }
}

}  // namespace

std::string ScalingOptions::validate() const {
  if (!(max_asymmetry > 0 && max_asymmetry < 1)) return "max_asymmetry must be in (0, 1)";
  if (!(bmi_min > 0 && bmi_max > bmi_min)) return "need 0 < bmi_min < bmi_max";
  for (double r : {knee_width_ratio, ankle_width_ratio, elbow_width_ratio})
    if (!(r > 0 && r < 0.2)) return "joint width ratios must be in (0, 0.2)";
  return "";
}

ScaledSubject scale_subject(const SubjectDescription& subject, const StaticMarkers& markers,
                            const std::map<std::string, KnownJointCentre>& known, const ScalingOptions& options) {
  if (const std::string e = options.validate(); !e.empty()) throw InputError("scaling options: " + e);
  ScaledSubject out = Scaler(subject, markers, known, options).run();
  finish_report(subject, options, out);
  return out;
}

}  // namespace bodytwin::calib
