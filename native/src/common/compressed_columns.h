#pragma once
// Internal: writing a compressed sparse column matrix (Eigen's storage) one column at a time, without triplets.

#include <algorithm>
#include <utility>
#include <vector>

namespace genusmap {

// Appends one column of a compressed sparse matrix: its (row, value) entries sorted by row, entries of the same row
// (parallel edges, if a mesh has any) added up. written: the entries so far, advanced.
inline void append_column(std::vector<std::pair<int, double>>& column, int* inner, double* value, int& written) {
  std::sort(column.begin(), column.end());
  const int begin = written;
  for (const auto& [r, x] : column) {
    if (written > begin && inner[written - 1] == r) {
      value[written - 1] += x;
      continue;
    }
    inner[written] = r;
    value[written++] = x;
  }
}

}  // namespace genusmap
