#include "genusmap/mesh/weld_vertices.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "common/union_find.h"

namespace genusmap {
namespace {

struct CellHash {
  size_t operator()(const std::array<std::int64_t, 3>& c) const {
    // large odd multipliers spread neighbouring cells over the table
    return static_cast<size_t>(c[0] * 73856093LL ^ c[1] * 19349663LL ^ c[2] * 83492791LL);
  }
};

}  // namespace

VectorXi weld_vertices(const Eigen::Ref<const RowMatrixX3d>& V, double distance, std::int64_t& merged,
                       const std::vector<char>& only) {
  if (!(distance > 0.0) || !std::isfinite(distance))
    throw std::invalid_argument("weld distance must be a positive finite number, got " + std::to_string(distance));
  const int n = static_cast<int>(V.rows());
  if (!only.empty() && only.size() != static_cast<size_t>(n))
    throw std::invalid_argument("weld_vertices: `only` needs one flag per vertex");
  auto welded = [&](int v) { return only.empty() || only[v]; };
  Eigen::RowVector3d lo = Eigen::RowVector3d::Constant(std::numeric_limits<double>::infinity());
  for (int v = 0; v < n; ++v)
    if (welded(v)) lo = lo.cwiseMin(V.row(v));

  // Each vertex goes into the cell of side `distance` containing it; a partner within `distance` lies in one of the
  // 27 cells around it.
  using Cell = std::array<std::int64_t, 3>;
  std::vector<Cell> cell_of(static_cast<size_t>(n));
  std::unordered_map<Cell, std::vector<int>, CellHash> grid;
  grid.reserve(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    if (!welded(v)) continue;
    for (int k = 0; k < 3; ++k) cell_of[v][k] = static_cast<std::int64_t>(std::floor((V(v, k) - lo[k]) / distance));
    grid[cell_of[v]].push_back(v);
  }

  UnionFind clusters(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) {
    if (!welded(v)) continue;
    const Cell& c = cell_of[v];
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int w : it->second) {
            // in units of the distance: its square would underflow for a mesh at 1e-300 (or overflow at 1e200)
            if (w >= v || ((V.row(v) - V.row(w)) / distance).squaredNorm() > 1.0) continue;
            clusters.unite(v, w);
          }
        }
  }

  VectorXi remap(n);
  merged = 0;
  for (int v = 0; v < n; ++v) {
    remap[v] = clusters.find(v);
    if (remap[v] != v) ++merged;
  }
  return remap;
}

}  // namespace genusmap
