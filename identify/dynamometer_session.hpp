#pragma once
/// \file
/// One dynamometer session as joint angle, angular velocity and torque time
/// series, read from C3D analog channels or from a CSV file, and its automatic
/// segmentation into isokinetic repetitions.
///
/// Conventions after reading (SI, the model's joint convention): q [rad] is
/// the joint angle with the sign of the muscle set (knee: 0 = straight,
/// flexion positive), q̇ [rad/s] its derivative, τ [N·m] the torque the
/// subject applies to the dynamometer arm expressed on q (positive = towards
/// positive q). A file's own convention is mapped by `angle_sign`,
/// `angle_offset` and `torque_sign`: q = angle_sign·angle·unit − angle_offset,
/// τ = torque_sign·torque·unit.
///
/// CSV layout: one header row of column names, then one row per sample,
/// separated by commas (or semicolons/tabs); a `time` column [s] is required
/// unless `rate_hz` is given.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace bodytwin::identify {

struct DynamometerChannels {
  std::string angle = "Angle";    ///< channel/column of the joint angle
  std::string torque = "Torque";  ///< channel/column of the torque
  std::string velocity;           ///< optional channel of the angular velocity; empty = differentiate the angle
  std::string time = "time";      ///< CSV time column [s] (ignored for C3D)
  /// Units: angle "deg" or "rad"; velocity "deg/s" or "rad/s"; torque "Nm", "Nmm" or "kNm".
  /// Empty = the unit the C3D file states (ANALOG:UNITS), else deg / deg/s / Nm.
  std::string angle_unit, velocity_unit, torque_unit;
  int angle_sign = 1;          ///< +1/−1: file angle direction relative to q
  double angle_offset = 0.0;   ///< [rad] subtracted after sign and unit conversion
  int torque_sign = 1;         ///< +1/−1: file torque direction relative to q
  double rate_hz = 0.0;        ///< CSV without a time column: sample rate [Hz]
  double filter_hz = 10.0;     ///< zero-lag Butterworth cut-off for angle and torque [Hz] (0 = none). Default 10 Hz.
  double resample_hz = 100.0;  ///< samples kept for fitting [Hz] (0 = all). Default 100 Hz.
  std::string validate() const;
};

/// A session, uniformly sampled.
struct DynamometerSession {
  std::string source;  ///< file it was read from
  double rate_hz = 0;
  double filter_hz = 0;                ///< low-pass cut-off applied [Hz] (0 = none)
  Eigen::VectorXd time, q, qdot, tau;  ///< s, rad, rad/s, N·m
  std::vector<std::string> warnings;
};

/// Reads a C3D (analog channels) or CSV file by extension. Throws InputError
/// naming the file and the channel: missing channel (listing those present),
/// unknown unit, constant angle, fewer than `min_samples` samples, non-finite values.
DynamometerSession read_dynamometer_session(const std::string& path, const DynamometerChannels& channels = {},
                                            int min_samples = 50);

/// Parses the text of a dynamometer CSV (the layout above) as
/// read_dynamometer_session reads a .csv file; `source` names it in messages.
DynamometerSession parse_dynamometer_csv(std::string_view text, const std::string& source,
                                         const DynamometerChannels& channels = {}, int min_samples = 50);

/// Builds a session from arrays (already in q/τ convention, SI), applying the
/// same checks, filtering and resampling; `source` names it in messages.
DynamometerSession make_dynamometer_session(const std::string& source, double rate_hz, Eigen::VectorXd q,
                                            Eigen::VectorXd tau, const DynamometerChannels& channels = {},
                                            int min_samples = 50, Eigen::VectorXd qdot = {});

struct SegmentOptions {
  double min_speed = 0.2;          ///< [rad/s] below this the arm is considered still. Default 0.2.
  double plateau_fraction = 0.9;   ///< keep samples with |q̇| ≥ this × the repetition's median speed. Default 0.9.
  double min_range = 0.17;         ///< [rad] a repetition must sweep at least this (≈ 10°). Default 0.17.
  double min_duration = 0.15;      ///< [s] and last at least this. Default 0.15 s.
  double hold_min_duration = 0.5;  ///< [s] isometric hold: still for at least this. Default 0.5 s.
  double hold_min_torque = 20.0;   ///< [N·m] and its torque varies by at least this (a contraction). Default 20.
  std::string validate() const;
};

/// One isokinetic repetition: samples [begin, end) of the session where the
/// arm moves at (near) constant speed in one direction, acceleration and
/// deceleration phases excluded.
struct Repetition {
  long begin = 0, end = 0;
  int direction = 0;            ///< sign of q̇ (+1 towards positive q); 0 = isometric hold
  double speed = 0;             ///< median |q̇| [rad/s]
  double q_min = 0, q_max = 0;  ///< angle range swept [rad]
};

/// Finds the repetitions automatically: isokinetic runs (direction ±1) and
/// isometric holds (direction 0): every contraction during a still period
/// whose torque departs from the rest torque (median of the period's first
/// 0.2 s) by at least hold_min_torque, keeping the samples within
/// plateau_fraction of its peak. Throws InputError naming the session
/// when none is found.
std::vector<Repetition> segment_repetitions(const DynamometerSession& s, const SegmentOptions& options = {});

}  // namespace bodytwin::identify
