#pragma once
/// @file shortest_paths.h
/// Dijkstra over mesh edges (Boost Graph), multi-source, with per-edge weights (infinite weight: edge blocked).

#include <limits>
#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

constexpr double kBlocked = std::numeric_limits<double>::infinity();

struct ShortestPaths {
  std::vector<double> distance;     ///< per vertex; infinity if unreachable
  std::vector<int> predecessor;     ///< per vertex: previous vertex on a shortest path (itself for sources)
  /// vertices from `v` back to its source, v first
  std::vector<int> path_to_source(int v) const;
};

/// @param[in] weights  per edge (SurfaceGraph edge ids); kBlocked excludes an edge; empty: edge lengths
ShortestPaths shortest_paths(const SurfaceGraph& graph, const std::vector<int>& sources,
                             const std::vector<double>& weights = {});

/// Two vertices approximately farthest apart along edges: the farthest vertex from `start`, then the farthest vertex
/// from that one (double sweep).
std::array<int, 2> farthest_pair(const SurfaceGraph& graph, int start = 0);

}  // namespace genusmap
