#include "calib/gait_cycle.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "model/kinematics.hpp"

namespace bodytwin::calib {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Times of the local maxima of `lead` (NaN: no sample): the largest within
/// ±min_interval/2, with samples at least min_interval/4 before and after it,
/// so a maximum at the edge of the data or of a gap is no peak.
std::vector<double> lead_peaks(const std::vector<double>& time, const std::vector<double>& lead, double min_interval) {
  std::vector<double> peaks;
  const double half = min_interval / 2;
  for (std::size_t r = 0; r < lead.size(); ++r) {
    if (!std::isfinite(lead[r])) continue;
    bool peak = true, before = false, after = false;
    for (std::size_t k = 0; k < lead.size() && peak; ++k) {
      if (k == r || !std::isfinite(lead[k]) || std::abs(time[k] - time[r]) > half) continue;
      peak = lead[k] < lead[r] || (lead[k] == lead[r] && k > r);
      before = before || time[k] <= time[r] - half / 2;
      after = after || time[k] >= time[r] + half / 2;
    }
    if (peak && before && after) peaks.push_back(time[r]);
  }
  return peaks;
}

/// The trial's heel marker of `side`: the model marker on the foot furthest
/// back in the foot's frame that the trial has; -1 if none.
int measured_heel(const Model& model, const Recording& trial, const std::string& side) {
  const int foot = model.body_index(side == "left" ? "foot_l" : "foot_r");
  int heel = -1;
  double back = INFINITY;
  for (const auto& mk : model.markers) {
    if (foot < 0 || mk.body != foot || mk.name.find("_CONTACT") != std::string::npos) continue;
    if (const int m = trial.find_marker(mk.name); m >= 0 && mk.position.x() < back) heel = m, back = mk.position.x();
  }
  return heel;
}

/// The measured heel at time t [s] (the nearest trial frame), NaN if not seen there.
Eigen::Vector3d heel_at(const Recording& trial, int heel, double t) {
  if (trial.frames() == 0 || !(trial.point_rate > 0)) return Eigen::Vector3d::Constant(NAN);
  const Eigen::Index f = static_cast<Eigen::Index>(std::lround((t - trial.time[0]) * trial.point_rate));
  if (f < 0 || f >= trial.frames() || !trial.markers[heel].visible(f)) return Eigen::Vector3d::Constant(NAN);
  return trial.markers[heel].at(f);
}

}  // namespace

std::string parse_gait_side(const std::string& value, const std::string& where) {
  const std::string v = lower(value);
  if (v == "left" || v == "right") return v;
  throw InputError(where + ": '" + value + "' is not a side; use left or right");
}

std::vector<double> event_heel_strikes(const Recording& trial, const std::string& side) {
  std::vector<double> t;
  for (const Event& e : trial.events) {
    const std::string label = lower(e.label);
    const bool strike = label == "foot strike" || label == "heel strike" || label == "fs" || label == "hs";
    if (strike && lower(e.context) == side) t.push_back(e.time);
  }
  std::sort(t.begin(), t.end());
  return t;
}

std::vector<double> heel_strikes(const Model& model, const std::vector<double>& time, const Eigen::MatrixXd& q,
                                 const Recording* trial, const std::string& side, const std::string& where,
                                 std::string* source, double min_interval) {
  const std::string contact_name = std::string(side == "left" ? "L" : "R") + "HEEL_CONTACT";
  int contact = -1;
  for (std::size_t k = 0; k < model.markers.size(); ++k)
    if (model.markers[k].name == contact_name) contact = static_cast<int>(k);
  const int measured = trial ? measured_heel(model, *trial, side) : -1;
  const int pelvis = model.body_index("pelvis");
  if ((contact < 0 && measured < 0) || pelvis < 0)
    throw InputError(where + ": the model has no " +
                     (pelvis < 0 ? std::string("body pelvis") : "marker " + contact_name) +
                     " to find heel strikes from (a model of bodytwin scale has both)");
  if (source)
    *source = "the " + side + " heel" + (measured >= 0 ? " marker " + trial->markers[measured].name : std::string()) +
              "'s lead over the pelvis (Zeni 2008)";
  Data data(model);
  const std::size_t n = time.size();
  std::vector<Eigen::Vector3d> heel(n, Eigen::Vector3d::Constant(NAN)), hip(n, Eigen::Vector3d::Constant(NAN));
  Eigen::Vector3d first = Eigen::Vector3d::Constant(NAN), last = first;
  for (std::size_t r = 0; r < n; ++r) {
    const Eigen::Index row = static_cast<Eigen::Index>(r);
    if (!q.row(row).allFinite()) continue;
    forward_kinematics(model, data, q.row(row).transpose());
    hip[r] = body_pose(data, pelvis).p;
    heel[r] = measured >= 0 ? heel_at(*trial, measured, time[r])
                            : point_position(data, model.markers[contact].body, model.markers[contact].position);
    if (!first.allFinite()) first = hip[r];
    last = hip[r];
  }
  Eigen::Vector3d forward = last - first;
  forward.z() = 0;  // horizontal progression (model frame z up)
  if (!(forward.norm() >= 0.2))
    throw InputError(where + ": the pelvis moves " + format_significant(forward.allFinite() ? forward.norm() : 0.0, 2) +
                     " m forward over the motion: not walking, so no heel strikes can be found from it");
  forward.normalize();
  std::vector<double> lead(n, NAN);
  for (std::size_t r = 0; r < n; ++r)
    if (heel[r].allFinite() && hip[r].allFinite()) lead[r] = (heel[r] - hip[r]).dot(forward);
  return lead_peaks(time, lead, min_interval);
}

GaitCycle first_gait_cycle(const Recording* trial, const Model& model, const std::vector<double>& time,
                           const Eigen::MatrixXd& q, const std::string& side, const std::string& where) {
  GaitCycle c;
  c.side = side;
  std::vector<double> strikes;
  if (trial) strikes = event_heel_strikes(*trial, side);
  c.source = "the trial's " + side + " Foot Strike events";
  if (strikes.size() < 2) strikes = heel_strikes(model, time, q, trial, side, where, &c.source);
  if (strikes.size() < 2)
    throw InputError(where + ": found " + std::to_string(strikes.size()) + " " + side + " heel strike" +
                     (strikes.size() == 1 ? "" : "s") + " (from " + c.source +
                     "), a gait cycle needs two; give a trial with a whole stride of that foot, or no gait cycle");
  c.start = strikes[0];
  c.end = strikes[1];
  return c;
}

}  // namespace bodytwin::calib
