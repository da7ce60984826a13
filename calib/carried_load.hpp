#pragma once
/// \file
/// A carried object (a box, a tool) as an external load on the hands in
/// inverse dynamics, from the object's measured trajectory: the load the
/// hands hold up is what the object's weight and acceleration demand,
///     F = m (g − a)     (Newton's second law for the object: the hands'
///                        force on it is m a − m g, and its reaction acts
///                        on the hands),
/// applied through the object's tracked point (its centre of mass), shared
/// equally among the listed bodies (both hands of a symmetric two-handed
/// grip). Its rotational inertia is left out: the lifting2017 box turns by
/// under 0.05 rad during a lift, so I α is a fraction of a N·m.
///
/// The load file (YAML; relative paths are relative to it):
///
///     carried_loads:
///       - name: box
///         mass_kg: 15
///         trajectory: stoop1_15kgBox_2D.csv   # the object's path
///         columns: [time, x, z, angle]        # optional; this is the default
///         bodies: [hand_l, hand_r]            # optional; this is the default
///         lift_height_m: 0.01                 # optional; this is the default
///         carried_s: [2.1, 3.6]               # optional: overrides lift_height_m
///         time_offset_s: -12.4                # optional: added to the trajectory's times
///
/// - `trajectory`: comma-separated numbers, no header, one row per sample at
///   a constant rate; `columns` names each: `time` [s], `x`, `y`, `z` [m],
///   lab frame of the motion (z up); any other name is read and ignored
///   (the study's fourth column is the box's angle). `time`, `x` and `z` are
///   required; a missing `y` is 0 (a sagittal-plane trajectory).
/// - `time_offset_s` puts the trajectory on the motion's clock, when the two
///   count from different origins (the lifting2017 tables count from the
///   capture's start, its cut C3D files from their first frame). `carried_s`
///   is on the motion's clock.
/// - The object is carried while it is more than `lift_height_m` above its
///   height at the first sample (a box on the floor or a table is held up by
///   its support, not by the hands), or within `carried_s` if given. Before
///   lift-off the hands may already take part of the weight; a trajectory
///   cannot tell how much, so that share is missing from the moments until
///   the object rises.
/// - The trajectory is filtered like the motion (zero-lag Butterworth at the
///   inverse dynamics' cut-off) and differentiated twice by central
///   differences, then interpolated linearly to the motion's times.
/// Units: SI (kg, m, s, N).

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace bodytwin::calib {

struct CarriedLoad {
  std::string name;    ///< e.g. "box"
  std::string source;  ///< "<load file>: carried_loads.0" for messages
  double mass = 0;     ///< [kg]
  std::vector<std::string> bodies = {"hand_l", "hand_r"};
  Eigen::VectorXd time;                          ///< [s], uniformly spaced
  Eigen::Matrix3Xd position;                     ///< [m] lab frame, per sample
  double lift_height = 0.01;                     ///< [m]
  std::optional<std::array<double, 2>> carried;  ///< [s] from, to
};

/// Reads a load file (layout above) and the trajectories it names. Throws
/// InputError / ParseError naming the file and field.
std::vector<CarriedLoad> read_carried_loads(const std::string& path);

/// The load at the given times: the total force on the bodies [N] and the
/// point it acts through [m], zero force where the object is not carried or
/// the time lies outside its trajectory.
struct LoadSamples {
  Eigen::Matrix3Xd force, point;
  std::vector<bool> carried;
};

/// `filter_hz` = 0: no filtering; `gravity` the model's [m/s²].
LoadSamples sample_load(const CarriedLoad& load, const std::vector<double>& time, const Eigen::Vector3d& gravity,
                        double filter_hz, int filter_order);

}  // namespace bodytwin::calib
