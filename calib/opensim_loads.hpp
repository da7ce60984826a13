#pragma once
/// \file
/// A recording's ground reactions as OpenSim's external loads: the .mot an
/// OpenSim ExternalLoads file points at, with the layout of OpenSim's own
/// examples (subject02_grf_HiFreq.mot in data/opensim): for plate k the
/// prefix is "" for the first and "<k-1>_" after, and the columns are every
/// plate's `ground_force_vx, _vy, _vz` [N] and `ground_force_px, _py, _pz`
/// [m], then every plate's `ground_torque_x, _y, _z` [N·m]: the force on
/// the subject applied at the centre of pressure, and the free moment there.
/// Where a plate is unloaded (no centre of pressure) its columns are 0, as
/// OpenSim writes them. Vectors are in the recording's lab frame; OpenSim's
/// ground has y up, so rotate a z-up lab first (calib/lab_frame.hpp, "x:-90").

#include "calib/opensim_table.hpp"
#include "calib/recording.hpp"

namespace bodytwin::calib {

/// The table at every `every`-th analog sample (1 = all), times on the
/// recording's clock. Throws InputError for a recording without force plates
/// or every < 1.
OpenSimTable ground_reaction_table(const Recording& rec, int every = 1);

}  // namespace bodytwin::calib
