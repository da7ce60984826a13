#pragma once
/// \file
/// Stature and body mass read off a motion trial, for scaling the template
/// (model/fullbody_template.hpp, De Leva 1996 proportions) when the trial is
/// all there is. The landmark scaler (calib/scaling.hpp) needs the pelvis's
/// lateral axis and medio-lateral joint widths, which a sagittal-plane
/// trial (every lateral coordinate 0) does not hold; stature and mass it
/// does:
/// - stature: the head markers' mean height above the floor in a standing
///   frame, divided by that height in the template's upright pose as a
///   fraction of the template's stature (both stand on their soles; the
///   template's head markers sit where Plug-in-Gait places LFHD/RFHD/LBHD/
///   RBHD). An upright standing frame is assumed: a bent head or knees
///   shorten the estimate.
/// - mass: the mean vertical force of all plates over a quiet-standing span
///   divided by g (a person standing still is carried by the plates alone).
/// Units: SI (m, kg, s).

#include <string>
#include <vector>

#include "calib/recording.hpp"

namespace bodytwin::calib {

/// [m] Stature from the named head markers at `frame` of `trial`, the floor
/// at lab height `floor_z`. Throws InputError naming the trial when none of
/// the markers is visible in that frame.
double stature_from_head_markers(const Recording& trial, Eigen::Index frame, double floor_z = 0,
                                 const std::vector<std::string>& names = {"LFHD", "RFHD", "LBHD", "RBHD"});

/// [kg] Mass from the plates' summed vertical force (along each plate's
/// normal, ForcePlate::normal_force) over [from, to] seconds
/// (plates' clock) divided by `g`. Throws InputError when the span holds no
/// sample or the force is not a plausible body weight (1–500 kg).
double mass_from_plates(const Recording& plates, double from, double to, double g = 9.81);

}  // namespace bodytwin::calib
