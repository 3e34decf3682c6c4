#pragma once
/// @file progress.h
/// Progress reports and cancellation for long computations. The callback is called now and then from the computing
/// thread with the fraction done (0..1) and the stage; returning false asks the computation to stop, which it does
/// by throwing Cancelled at the next safe point, before anything is returned.

#include <functional>
#include <stdexcept>
#include <string>

namespace genusmap {

using Progress = std::function<bool(double fraction, const std::string& stage)>;

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

/// Calls `progress` (if set) and throws Cancelled if it returns false.
inline void report_progress(const Progress& progress, double fraction, const std::string& stage) {
  if (progress && !progress(fraction, stage)) throw Cancelled();
}

}  // namespace genusmap
