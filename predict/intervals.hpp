#pragma once
/// \file
/// The one limit on shooting-interval counts that every task's options share.

#include <cmath>

namespace bodytwin::predict {

/// Shooting intervals per stage or phase at most: the count sizes every array
/// of the transcription, and an NLP beyond it is one no one waits for (a typo
/// such as 1e12 would otherwise allocate it).
constexpr int kMaxStageIntervals = 1000;

/// Whether c is a whole number of intervals from 1 to kMaxStageIntervals (false for NaN).
inline bool is_interval_count(double c) { return c >= 1 && c <= kMaxStageIntervals && c == std::floor(c); }

}  // namespace bodytwin::predict
