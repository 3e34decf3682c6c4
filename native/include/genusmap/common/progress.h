#pragma once
/// @file progress.h
/// Progress reports and cancellation for long computations. The callback is called now and then from the computing
/// thread with the fraction done (0..1) and the stage; returning false asks the computation to stop, which it does
/// by throwing Cancelled at the next safe point, before anything is returned.

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>

namespace genusmap {

using Progress = std::function<bool(double fraction, const std::string& stage)>;

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// `progress` seen through the range [from, to] of its fractions: a report of f in 0..1 reaches it as
/// from + f (to - from), so a stage that reports 0..1 of its own work can run as one part of a longer one.
inline Progress progress_range(const Progress& progress, double from, double to) {
  if (!progress) return {};
  return [progress, from, to](double fraction, const std::string& stage) {
    return progress(from + (to - from) * std::min(std::max(fraction, 0.0), 1.0), stage);
  };
}

/// Calls `progress` (if set) and throws Cancelled if it returns false.
inline void report_progress(const Progress& progress, double fraction, const std::string& stage) {
  if (progress && !progress(fraction, stage)) throw Cancelled();
}

}  // namespace genusmap
