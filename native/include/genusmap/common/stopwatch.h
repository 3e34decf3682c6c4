#pragma once
/// @file stopwatch.h
/// Wall-clock timing of named stages, appended to a Findings' timings.

#include <chrono>
#include <string>
#include <vector>

#include "genusmap/common/findings.h"

namespace genusmap {

/// Measures consecutive stages: `lap("read")` records the time since construction or the previous lap.
class Stopwatch {
 public:
  explicit Stopwatch(std::vector<StageTime>& out) : out_(out), last_(Clock::now()) {}
  void lap(const std::string& stage) {
    const auto now = Clock::now();
    out_.push_back({stage, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::vector<StageTime>& out_;
  Clock::time_point last_;
};

}  // namespace genusmap
