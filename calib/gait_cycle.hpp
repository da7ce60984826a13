#pragma once
/// \file
/// The gait cycle of a walking trial, for time axes in % of the cycle: from
/// one heel strike of a foot to its next. Heel strikes come from the trial's
/// own events when it has them (Vicon Nexus writes "Foot Strike" with the
/// context "Left"/"Right"), else from the motion by the coordinate method of
/// Zeni, Richards & Higginson 2008 (Gait Posture 27:710-714): a heel strike is
/// where the heel is furthest ahead of the pelvis along the direction of
/// progression (they report heel-strike errors of 16 ± 15 ms against force
/// plates on treadmill and overground walking).
///
/// Units: seconds; the motion's q in rad | m, model frame z up.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "calib/recording.hpp"
#include "model/model.hpp"

namespace bodytwin::calib {

struct GaitCycle {
  std::string side;           ///< "left" or "right"
  double start = 0, end = 0;  ///< [s] the heel strike and the next of the same foot
  std::string source;         ///< how the strikes were found, for labels and summaries
  /// `t` [s] in % of the cycle (0 at `start`, 100 at `end`; outside: < 0 or > 100).
  double percent(double t) const { return 100.0 * (t - start) / (end - start); }
};

/// "left" / "right" from a flag or key value; InputError naming `where` otherwise.
std::string parse_gait_side(const std::string& value, const std::string& where);

/// Foot-strike times [s] of `side` among the recording's events (label "Foot
/// Strike", "Heel Strike", "FS" or "HS", and context "Left"/"Right", any
/// case), sorted.
std::vector<double> event_heel_strikes(const Recording& trial, const std::string& side);

/// Heel strikes [s] of `side` in a motion (rows of `q` at `time`, model DoF
/// columns; NaN rows are skipped) by Zeni et al. 2008: the local maxima of the
/// heel's lead over the pelvis along the progression (the pelvis's net
/// horizontal displacement). The pelvis is the fitted origin of body "pelvis".
/// The heel is the measured heel marker when `trial` has one (the model's
/// marker on foot_l/foot_r furthest back in the foot's frame, at the trial
/// frame of each row's time): a foot whose markers are not seen keeps its
/// last fitted pose, so the fitted heel can jump when they reappear. Without
/// it, the model's L/RHEEL_CONTACT point. A maximum counts when it is the
/// largest within ±min_interval/2 and that window has samples at least
/// min_interval/4 before and after it (not the edge of the motion or a gap).
/// `source` (if given) says which heel was used. Throws InputError naming
/// `where` when the model lacks the heel point or pelvis, or the pelvis does
/// not move forward at least 0.2 m.
std::vector<double> heel_strikes(const Model& model, const std::vector<double>& time, const Eigen::MatrixXd& q,
                                 const Recording* trial, const std::string& side, const std::string& where,
                                 std::string* source = nullptr, double min_interval = 0.7);

/// The first complete cycle of `side`: from the trial's events when it has
/// two or more strikes of that foot, else from heel_strikes. Throws
/// InputError naming `where` when neither gives two.
GaitCycle first_gait_cycle(const Recording* trial, const Model& model, const std::vector<double>& time,
                           const Eigen::MatrixXd& q, const std::string& side, const std::string& where);

}  // namespace bodytwin::calib
