#pragma once
/// @file stopwatch.h
/// Wall-clock timing of named stages, appended to a Findings' timings.

#include <chrono>
#include <string>
#include <vector>

#include "genusmap/common/findings.h"

namespace genusmap {

/// Measures consecutive stages: `lap("read")` adds the time since construction, the previous lap or `restart()` to
/// the stage of that name (a stage met several times, e.g. once per component, accumulates).
class Stopwatch {
 public:
  explicit Stopwatch(std::vector<StageTime>& out) : out_(out), last_(Clock::now()) {}
  void lap(const std::string& stage) {
    const auto now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    for (StageTime& t : out_)
      if (t.stage == stage) {
        t.seconds += seconds;
        return;
      }
    out_.push_back({stage, seconds});
  }
  /// Starts the next lap now, without recording the time since the last one.
  void restart() { last_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  std::vector<StageTime>& out_;
  Clock::time_point last_;
};

}  // namespace genusmap
