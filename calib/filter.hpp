#pragma once
/// \file
/// Zero-lag Butterworth low-pass filtering and resampling of recordings.
///
/// Zero lag: a Butterworth low-pass of order/2 is run forward then backward
/// (Winter, Biomechanics and Motor Control of Human Movement, 4th ed. 2009,
/// §3.4.4), so `order` is the order of the combined filter and must be even.
/// Each pass's cut-off is raised by 1 / (sqrt(2) - 1)^(1 / order) (0.802 for
/// order 4, Winter's correction) so that the combined response is -3 dB at
/// `cutoff_hz`; it is pre-warped for the bilinear transform. Ends are padded
/// by odd reflection and the filter starts in its steady state. Every
/// contiguous run of visible frames is filtered on its own (gaps stay gaps).

#include <string>

#include "calib/recording.hpp"

namespace bodytwin::calib {

struct ButterworthOptions {
  int order = 4;           ///< order of the combined (forward + backward) filter; even, 2..16. Default 4.
  double cutoff_hz = 6.0;  ///< -3 dB frequency, Hz; below half the sampling rate. Default 6 Hz (gait markers).
  bool analogs = false;    ///< also filter analog channels (at analog_rate). Default: markers only.
  std::string validate(double rate_hz) const;
};

/// Filters a uniformly sampled signal in place (NaN-free run). Throws InputError for bad options.
void butterworth_zero_lag(Eigen::Ref<Eigen::VectorXd> x, double rate_hz, const ButterworthOptions& options);

/// Filters every marker coordinate (and analog channel if options.analogs) of `rec` in place.
void filter_recording(Recording& rec, const ButterworthOptions& options);

/// Memory a resampled recording may take: 8 GB. The frame count grows with
/// the rate, so a mistyped rate (1e7 Hz for 100 Hz) would otherwise allocate
/// until the machine runs out; 8 GB holds 10 minutes of 200 markers with
/// 64 analog channels at 1 kHz, far beyond any motion-capture trial.
constexpr double kMaxResampledBytes = 8e9;

/// A copy of `rec` sampled at `rate_hz`: markers by natural cubic splines
/// through each visible run (frames inside gaps stay missing), analog
/// channels and plate outputs by linear interpolation at rate_hz times the
/// original samples per frame, so the C3D layout stays valid. Events keep
/// their times; residuals become 0 (interpolated). Throws InputError if
/// rate_hz is not positive, or if the copy would take more than
/// kMaxResampledBytes (the message names --resample, the size and the
/// highest rate that fits).
Recording resample(const Recording& rec, double rate_hz);

}  // namespace bodytwin::calib
