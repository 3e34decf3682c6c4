#pragma once
/// @file findings.h
/// What a stage of the library found or changed in the user's data: repairs it made and warnings it raises.
/// Every algorithm reports through these instead of printing.

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace genusmap {

/// One kind of problem found in the input, aggregated over all its occurrences.
struct Finding {
  std::string kind;      ///< machine-readable kind, e.g. "nonmanifold_vertex", "degenerate_face"
  std::int64_t count;    ///< how many occurrences
  std::int64_t example;  ///< index (in the user's input numbering) of the first occurrence; -1 if none
  std::string message;   ///< a sentence a user can act on, naming the first occurrence
};

/// Time spent in one named stage, in seconds.
struct StageTime {
  std::string stage;
  double seconds;
};

/// Adds each stage's time of `more` to the stage of that name in `timings`, or appends it.
inline void add_timings(std::vector<StageTime>& timings, const std::vector<StageTime>& more) {
  for (const StageTime& t : more) {
    auto it = std::find_if(timings.begin(), timings.end(), [&](const StageTime& x) { return x.stage == t.stage; });
    if (it == timings.end())
      timings.push_back(t);
    else
      it->seconds += t.seconds;
  }
}

/// Repairs made and warnings raised while building or analysing a mesh, plus stage timings.
struct Findings {
  std::vector<Finding> repairs;   ///< changes made so the mesh can be processed (the input arrays are never modified)
  std::vector<Finding> warnings;  ///< things kept as they are that the user should know about
  std::vector<StageTime> timings;
};

/// "%.3g" of x: the few digits a message needs.
inline std::string short_number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

}  // namespace genusmap
