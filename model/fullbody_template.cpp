#include "model/fullbody_template.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"

namespace bodytwin {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

const std::array<const char*, 16> kSegments = {
    "pelvis",    "middle_trunk", "upper_trunk", "head",    "upper_arm_l", "forearm_l", "hand_l",  "upper_arm_r",
    "forearm_r", "hand_r",       "thigh_l",     "shank_l", "foot_l",      "thigh_r",   "shank_r", "foot_r"};

struct DofSpec {
  std::string name;
  Eigen::Vector3d axis;
  double lower, upper;  // [rad] or [m]
  JointType type = JointType::Revolute;
};

/// Adds an anatomical joint group ending in `segment`'s body; returns that body.
int add_group(Model& m, int parent, const Eigen::Vector3d& offset, const std::string& group, const std::string& segment,
              const std::vector<DofSpec>& dofs, const SpatialInertia<double>& I, const std::string& order) {
  JointGroup g{group, {}, order};
  int body = parent;
  for (size_t k = 0; k < dofs.size(); ++k) {
    const bool last = k + 1 == dofs.size();
    const auto X = k == 0 ? Transform<double>::translation(offset) : Transform<double>::identity();
    body = m.add_body(body, X, dofs[k].type, dofs[k].axis, last ? I : SpatialInertia<double>(),
                      last ? segment : segment + "__" + dofs[k].name, dofs[k].name, dofs[k].lower, dofs[k].upper);
    g.dofs.push_back(body);
  }
  m.groups.push_back(g);
  m.segments.push_back(Segment{segment, body});
  return body;
}

SpatialInertia<double> inertia_of(const FullBodyDimensions& d, const std::string& seg) {
  auto it = d.inertial.find(seg);
  if (it == d.inertial.end()) throw ModelError("full-body model: no inertial parameters for segment '" + seg + "'");
  return SpatialInertia<double>::from_com(it->second.mass, it->second.com, it->second.inertia_com);
}

Eigen::Vector3d ex() { return Eigen::Vector3d::UnitX(); }
Eigen::Vector3d ey() { return Eigen::Vector3d::UnitY(); }
Eigen::Vector3d ez() { return Eigen::Vector3d::UnitZ(); }

/// Segment inertial parameters from a De Leva row: CM along the segment axis
/// `dir` from the proximal frame origin, radii about x (sagittal axis), y
/// (transverse axis) and the long axis.
SegmentInertial deleva_segment(const DeLevaRow& r, double mass_scale, double body_mass, double length,
                               const Eigen::Vector3d& origin_to_first_end, const Eigen::Vector3d& first_to_second,
                               bool long_axis_x = false) {
  SegmentInertial s;
  s.mass = r.mass_pct / 100.0 * mass_scale * body_mass;
  s.com = origin_to_first_end + r.com_pct / 100.0 * first_to_second;
  const double k_sag = r.r_sag_pct / 100.0 * length, k_trans = r.r_trans_pct / 100.0 * length,
               k_long = r.r_long_pct / 100.0 * length;
  Eigen::Vector3d diag;
  if (long_axis_x)  // the foot lies along x: long about x, transverse about y, sagittal about z
    diag << k_long * k_long, k_trans * k_trans, k_sag * k_sag;
  else
    diag << k_sag * k_sag, k_trans * k_trans, k_long * k_long;
  s.inertia_com = (s.mass * diag).asDiagonal();
  return s;
}

}  // namespace

const std::array<const char*, 16>& fullbody_segment_names() { return kSegments; }

void apply_deleva_inertia(FullBodyDimensions& d) {
  const Sex sx = d.sex;
  double pct_sum = 0;
  for (const char* seg : {"head", "upper_trunk", "middle_trunk", "lower_trunk"})
    pct_sum += deleva1996_row(sx, seg).mass_pct;
  for (const char* seg : {"upper_arm", "forearm", "hand", "thigh", "shank", "foot"})
    pct_sum += 2 * deleva1996_row(sx, seg).mass_pct;
  const double ms = 100.0 / pct_sum;  // female percentages sum to 99.99 %
  const double M = d.mass;
  auto row = [&](const char* s) {
    auto it = d.deleva_endpoints.find(s);
    return deleva1996_row(sx, s, it == d.deleva_endpoints.end() ? "" : it->second);
  };
  const Eigen::Vector3d up = ez(), down = -ez();
  // Trunk segments: frame at the lower end, De Leva's first endpoint is the upper one.
  d.inertial["pelvis"] =
      deleva_segment(row("lower_trunk"), ms, M, d.lower_trunk, d.lower_trunk * up, d.lower_trunk * down);
  d.inertial["middle_trunk"] =
      deleva_segment(row("middle_trunk"), ms, M, d.middle_trunk, d.middle_trunk * up, d.middle_trunk * down);
  d.inertial["upper_trunk"] =
      deleva_segment(row("upper_trunk"), ms, M, d.upper_trunk, d.upper_trunk * up, d.upper_trunk * down);
  // Head: frame at the neck joint; VERT is neck + head above it.
  d.inertial["head"] = deleva_segment(row("head"), ms, M, d.head, (d.neck + d.head) * up, d.head * down);
  for (int s = 0; s < 2; ++s) {
    const std::string sfx = s == 0 ? "_l" : "_r";
    d.inertial["upper_arm" + sfx] =
        deleva_segment(row("upper_arm"), ms, M, d.upper_arm[s], Eigen::Vector3d::Zero(), d.upper_arm[s] * down);
    d.inertial["forearm" + sfx] =
        deleva_segment(row("forearm"), ms, M, d.forearm[s], Eigen::Vector3d::Zero(), d.forearm[s] * down);
    d.inertial["hand" + sfx] = deleva_segment(row("hand"), ms, M, d.hand[s], Eigen::Vector3d::Zero(), d.hand[s] * down);
    d.inertial["thigh" + sfx] =
        deleva_segment(row("thigh"), ms, M, d.thigh[s], Eigen::Vector3d::Zero(), d.thigh[s] * down);
    d.inertial["shank" + sfx] =
        deleva_segment(row("shank"), ms, M, d.shank[s], Eigen::Vector3d::Zero(), d.shank[s] * down);
    // Foot: HEEL -> TTIP along x, at half the ankle height above the sole.
    const Eigen::Vector3d heel(-d.heel_offset[s], 0, -0.5 * d.ankle_height[s]);
    d.inertial["foot" + sfx] =
        deleva_segment(row("foot"), ms, M, d.foot_length[s], heel, d.foot_length[s] * ex(), true);
  }
}

FullBodyDimensions generic_dimensions(double stature, double mass, Sex sex) {
  if (!(stature >= kMinStature && stature <= kMaxStature))
    throw InputError("stature " + format_significant(stature, 4) + " m is outside " +
                     format_significant(kMinStature, 2) + "-" + format_significant(kMaxStature, 2) +
                     " m, the range of the De Leva template; give it in metres");
  if (!(mass >= kMinMass && mass <= kMaxMass))
    throw InputError("mass " + format_significant(mass, 4) + " kg is outside " + format_significant(kMinMass, 2) + "-" +
                     format_significant(kMaxMass, 3) + " kg, the range of the De Leva template");
  FullBodyDimensions d;
  d.stature = stature;
  d.mass = mass;
  d.sex = sex;
  const auto ref = deleva1996_reference(sex);
  const double k = stature / ref.stature_m;  // De Leva lengths scale with stature
  auto L = [&](const char* s) { return deleva1996_row(sex, s).length_mm / 1000.0 * k; };
  d.lower_trunk = L("lower_trunk");
  d.middle_trunk = L("middle_trunk");
  d.upper_trunk = L("upper_trunk");
  d.head = L("head");
  // Proportions of stature (Winter, Biomechanics and Motor Control of Human
  // Movement, 4th ed., Fig. 4.1): ankle height 0.039 H, hip width 0.191 H,
  // shoulder width 0.259 H; the shoulder joint centre ~ 0.012 H below the
  // suprasternale; the neck closes the stature.
  const double ankle_h = 0.039 * stature;
  d.hip_half_width = 0.5 * 0.191 * stature * 0.5;  // HJC spacing ~ half the hip breadth
  d.shoulder_half_width = 0.5 * 0.259 * stature * 0.75;
  d.shoulder_drop = 0.012 * stature;
  for (int s = 0; s < 2; ++s) {
    d.upper_arm[s] = L("upper_arm");
    d.forearm[s] = L("forearm");
    d.hand[s] = L("hand");
    d.thigh[s] = L("thigh");
    d.shank[s] = L("shank");
    d.ankle_height[s] = ankle_h;
    d.foot_length[s] = L("foot");
    d.heel_offset[s] = 0.19 * d.foot_length[s];
  }
  d.neck = stature - (ankle_h + d.shank[0] + d.thigh[0] + d.lower_trunk + d.middle_trunk + d.upper_trunk + d.head);
  apply_deleva_inertia(d);
  return d;
}

Model build_fullbody_model(const FullBodyDimensions& d) {
  auto positive = [](double v, const char* what) {
    if (!(v > 0)) throw ModelError(std::string("full-body model: length '") + what + "' must be positive");
  };
  positive(d.lower_trunk, "lower_trunk");
  positive(d.middle_trunk, "middle_trunk");
  positive(d.upper_trunk, "upper_trunk");
  positive(d.neck, "neck");
  positive(d.head, "head");
  if (!d.hip_centres) positive(d.hip_half_width, "hip_half_width");
  if (!d.shoulder_centres) positive(d.shoulder_half_width, "shoulder_half_width");
  for (int s = 0; s < 2; ++s) {
    positive(d.upper_arm[s], "upper_arm");
    positive(d.forearm[s], "forearm");
    positive(d.hand[s], "hand");
    positive(d.thigh[s], "thigh");
    positive(d.shank[s], "shank");
    positive(d.ankle_height[s], "ankle_height");
    positive(d.foot_length[s], "foot_length");
  }

  Model m;
  m.name = "bodytwin_fullbody";
  m.root_link = "world";
  const double H = d.stature;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();

  // Where each hip and shoulder joint centre sits in its parent frame.
  std::array<Eigen::Vector3d, 2> hip, shoulder;
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;  // +y is left
    hip[s] = d.hip_centres ? (*d.hip_centres)[s] : Eigen::Vector3d(0, side * d.hip_half_width, 0);
    shoulder[s] = d.shoulder_centres
                      ? (*d.shoulder_centres)[s]
                      : Eigen::Vector3d(0, side * d.shoulder_half_width, d.upper_trunk - d.shoulder_drop);
    if (!hip[s].allFinite() || !shoulder[s].allFinite())
      throw ModelError("full-body model: hip or shoulder joint centre is not finite");
  }

  // Root: the pelvis origin (MIDH) starts where the right sole touches the ground.
  const double hip_height = d.ankle_height[1] + d.shank[1] + d.thigh[1] - hip[1].z();
  const int pelvis =
      add_group(m, -1, Eigen::Vector3d(0, 0, hip_height), "root", "pelvis",
                {{"root_tx", ex(), -100, 100, JointType::Prismatic},
                 {"root_ty", ey(), -100, 100, JointType::Prismatic},
                 {"root_tz", ez(), -100, 100, JointType::Prismatic},
                 {"root_tilt", ey(), -kInf, kInf},
                 {"root_list", ex(), -kInf, kInf},
                 {"root_rotation", ez(), -kInf, kInf}},
                inertia_of(d, "pelvis"),
                "translations x, y, z (world); then tilt(y), list(x'), rotation(z''); singular at list = +-90 deg");
  // Root translation is relative to the q = 0 pose: X_T puts the pelvis at hip height.

  auto spine = [&](int parent, double offset, const std::string& j, const std::string& seg, double flo, double fhi,
                   double bend, double rot) {
    return add_group(m, parent, Eigen::Vector3d(0, 0, offset), j, seg,
                     {{j + "_flexion", ey(), flo * kDeg, fhi * kDeg},
                      {j + "_bending", ex(), -bend * kDeg, bend * kDeg},
                      {j + "_rotation", ez(), -rot * kDeg, rot * kDeg}},
                     inertia_of(d, seg), "flexion(y), bending(x'), rotation(z'')");
  };
  // Spinal ranges: lumbar from stoop-lifting needs (flexion to 90 deg);
  // thoracic and cervical from AAOS normal ranges.
  const int mid = spine(pelvis, d.lower_trunk, "lumbar", "middle_trunk", -30, 90, 35, 45);
  const int upper = spine(mid, d.middle_trunk, "thoracic", "upper_trunk", -25, 45, 30, 35);
  spine(upper, d.upper_trunk, "neck", "head", -60, 50, 45, 80);

  const std::string sfx[2] = {"_l", "_r"};
  for (int s = 0; s < 2; ++s) {
    const double mirror = s == 0 ? -1.0 : 1.0;  // adduction / internal rotation axis sign
    const std::string x = sfx[s];
    const int ua = add_group(m, upper, shoulder[s], "shoulder" + x, "upper_arm" + x,
                             {{"shoulder_flexion" + x, -ey(), -60 * kDeg, 180 * kDeg},
                              {"shoulder_adduction" + x, mirror * ex(), -170 * kDeg, 45 * kDeg},
                              {"shoulder_rotation" + x, mirror * ez(), -90 * kDeg, 70 * kDeg}},
                             inertia_of(d, "upper_arm" + x), "flexion(-y), adduction(x'), internal rotation(z'')");
    // Elbow flexion moves an intermediate body; pronation then moves the forearm.
    JointGroup elbow{"elbow" + x, {}, "flexion(-y)"};
    const int el = m.add_body(ua, Transform<double>::translation(Eigen::Vector3d(0, 0, -d.upper_arm[s])),
                              JointType::Revolute, -ey(), SpatialInertia<double>(),
                              "forearm" + x + "__elbow_flexion" + x, "elbow_flexion" + x, 0, 150 * kDeg);
    elbow.dofs.push_back(el);
    m.groups.push_back(elbow);
    const int fa = add_group(m, el, zero, "radioulnar" + x, "forearm" + x,
                             {{"pronation" + x, mirror * ez(), -10 * kDeg, 170 * kDeg}}, inertia_of(d, "forearm" + x),
                             "pronation(z) from supination (anatomical position)");
    add_group(m, fa, Eigen::Vector3d(0, 0, -d.forearm[s]), "wrist" + x, "hand" + x,
              {{"wrist_flexion" + x, -ey(), -70 * kDeg, 80 * kDeg}}, inertia_of(d, "hand" + x), "flexion(-y)");
  }
  for (int s = 0; s < 2; ++s) {
    const double mirror = s == 0 ? -1.0 : 1.0;
    const std::string x = sfx[s];
    const int th = add_group(m, pelvis, hip[s], "hip" + x, "thigh" + x,
                             {{"hip_flexion" + x, -ey(), -30 * kDeg, 120 * kDeg},
                              {"hip_adduction" + x, mirror * ex(), -45 * kDeg, 30 * kDeg},
                              {"hip_rotation" + x, mirror * ez(), -45 * kDeg, 45 * kDeg}},
                             inertia_of(d, "thigh" + x), "flexion(-y), adduction(x'), internal rotation(z'')");
    const int sh =
        add_group(m, th, Eigen::Vector3d(0, 0, -d.thigh[s]), "knee" + x, "shank" + x,
                  {{"knee_flexion" + x, ey(), -5 * kDeg, 150 * kDeg}}, inertia_of(d, "shank" + x), "flexion(y)");
    add_group(m, sh, Eigen::Vector3d(0, 0, -d.shank[s]), "ankle" + x, "foot" + x,
              {{"ankle_flexion" + x, -ey(), -50 * kDeg, 30 * kDeg},
               {"ankle_inversion" + x, mirror * ex(), -20 * kDeg, 35 * kDeg}},
              inertia_of(d, "foot" + x), "dorsiflexion(-y), inversion(x')");
  }

  // Markers: Plug-in-Gait names at generic landmark positions (proportions of
  // stature; the scaling step places them from the static trial instead).
  auto seg = [&](const std::string& n) { return m.segments[m.segment_index(n)].body; };
  const double h = H / 1.75;
  m.add_marker("LASI", seg("pelvis"), Eigen::Vector3d(0.050 * h, 0.125 * h, 0.085 * h));
  m.add_marker("RASI", seg("pelvis"), Eigen::Vector3d(0.050 * h, -0.125 * h, 0.085 * h));
  m.add_marker("LPSI", seg("pelvis"), Eigen::Vector3d(-0.110 * h, 0.045 * h, 0.100 * h));
  m.add_marker("RPSI", seg("pelvis"), Eigen::Vector3d(-0.110 * h, -0.045 * h, 0.100 * h));
  m.add_marker("C7", seg("upper_trunk"), Eigen::Vector3d(-0.08 * h, 0, d.upper_trunk + 0.03 * h));
  m.add_marker("CLAV", seg("upper_trunk"), Eigen::Vector3d(0.07 * h, 0, d.upper_trunk));
  m.add_marker("STRN", seg("upper_trunk"), Eigen::Vector3d(0.10 * h, 0, 0.0));
  m.add_marker("T10", seg("middle_trunk"), Eigen::Vector3d(-0.10 * h, 0, d.middle_trunk));
  m.add_marker("LFHD", seg("head"), Eigen::Vector3d(0.08 * h, 0.05 * h, d.neck + 0.12 * h));
  m.add_marker("RFHD", seg("head"), Eigen::Vector3d(0.08 * h, -0.05 * h, d.neck + 0.12 * h));
  m.add_marker("LBHD", seg("head"), Eigen::Vector3d(-0.08 * h, 0.05 * h, d.neck + 0.12 * h));
  m.add_marker("RBHD", seg("head"), Eigen::Vector3d(-0.08 * h, -0.05 * h, d.neck + 0.12 * h));
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1.0 : -1.0;
    const std::string L = s == 0 ? "L" : "R", x = sfx[s];
    m.add_marker(L + "SHO", seg("upper_arm" + x), Eigen::Vector3d(0, side * 0.02 * h, 0.04 * h));
    m.add_marker(L + "ELB", seg("forearm" + x), Eigen::Vector3d(0, side * 0.035 * h, 0));
    m.add_marker(L + "WRA", seg("hand" + x), Eigen::Vector3d(0, side * 0.03 * h, 0));
    m.add_marker(L + "WRB", seg("hand" + x), Eigen::Vector3d(0, -side * 0.03 * h, 0));
    m.add_marker(L + "FIN", seg("hand" + x), Eigen::Vector3d(0, 0, -d.hand[s]));
    m.add_marker(L + "THI", seg("thigh" + x), Eigen::Vector3d(0.0, side * 0.07 * h, -0.5 * d.thigh[s]));
    m.add_marker(L + "KNE", seg("shank" + x), Eigen::Vector3d(0, side * 0.05 * h, 0));
    m.add_marker(L + "TIB", seg("shank" + x), Eigen::Vector3d(0, side * 0.045 * h, -0.5 * d.shank[s]));
    m.add_marker(L + "ANK", seg("foot" + x), Eigen::Vector3d(0, side * 0.035 * h, 0));
    m.add_marker(L + "HEE", seg("foot" + x), Eigen::Vector3d(-d.heel_offset[s], 0, -0.6 * d.ankle_height[s]));
    m.add_marker(L + "TOE", seg("foot" + x),
                 Eigen::Vector3d(0.75 * d.foot_length[s] - d.heel_offset[s], 0, -0.6 * d.ankle_height[s]));
    // Contact points on the sole (for ground constraints).
    m.add_marker(L + "HEEL_CONTACT", seg("foot" + x), Eigen::Vector3d(-d.heel_offset[s], 0, -d.ankle_height[s]));
    m.add_marker(L + "TOE_CONTACT", seg("foot" + x),
                 Eigen::Vector3d(d.foot_length[s] - d.heel_offset[s], 0, -d.ankle_height[s]));
  }
  m.update_inertias();
  m.validate();
  return m;
}

}  // namespace bodytwin
