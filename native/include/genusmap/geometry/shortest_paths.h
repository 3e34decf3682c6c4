#pragma once
/// @file shortest_paths.h
/// Dijkstra over mesh edges (on a Boost Graph CSR graph), multi-source, with per-edge weights (infinite weight: edge
/// blocked).

#include <limits>
#include <memory>
#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

constexpr double kBlocked = std::numeric_limits<double>::infinity();

struct ShortestPaths {
  std::vector<double> distance;  ///< per vertex; infinity if unreachable
  std::vector<int> predecessor;  ///< per vertex: previous vertex on a shortest path (itself for sources)
  /// vertices from `v` back to its source, v first
  std::vector<int> path_to_source(int v) const;
};

/// @param[in] weights  per edge (SurfaceGraph edge ids); kBlocked excludes an edge; empty: edge lengths
ShortestPaths shortest_paths(const SurfaceGraph& graph, const std::vector<int>& sources,
                             const std::vector<double>& weights = {});

/// Multi-source shortest paths to which sources are added over time (e.g. each new seam path becomes a source):
/// the edge graph is built once and the distances so far are kept, so the result equals shortest_paths from all
/// sources added so far. Each search takes only the vertices its sources bring nearer (a decrease-only update), so a
/// first one costs in proportion to the vertices it reaches. With targets a search stops once they are final.
class GrowingShortestPaths {
 public:
  /// @param[in] weights  per edge, as for shortest_paths (kBlocked excludes an edge; empty: edge lengths)
  GrowingShortestPaths(const SurfaceGraph& graph, const std::vector<double>& weights = {});
  ~GrowingShortestPaths();
  GrowingShortestPaths(const GrowingShortestPaths&) = delete;
  GrowingShortestPaths& operator=(const GrowingShortestPaths&) = delete;
  /// @param[in] targets  if given, the search may stop as soon as every target's distance is final: the targets'
  ///                     distances and paths are then exact, other vertices' distances upper bounds (each with a
  ///                     real path to a source). The next call resumes what was left, so every call is exact for its
  ///                     own targets, and with no targets for every vertex.
  void add_sources(const std::vector<int>& sources, const std::vector<int>& targets = {});
  const ShortestPaths& paths() const;
  /// Forgets every source and distance, keeping the edge graph, so that one object serves many separate searches; it
  /// takes time in proportion to the vertices the searches reached.
  void clear();
  /// Changes an edge's weight for the searches after the next clear(): kBlocked takes the edge out, and any weight
  /// may be given back to an edge that had a finite one at construction (only those are in the edge graph).
  /// Throws std::invalid_argument for a finite weight on another edge, std::out_of_range for an edge out of range.
  void set_weight(int edge, double weight);
  /// The paths, moved out (the search is empty after).
  ShortestPaths release();

 private:
  struct Impl;
  // Dijkstra's search, a decrease-only update of the distances so far (see add_sources)
  static void search(Impl& s, const std::vector<int>& sources, const std::vector<int>& targets);
  std::unique_ptr<Impl> impl_;
};

/// Shortest path from `from` to `to` over the edges whose two ends are both in `region` (vertex ids, each listed
/// once) and whose weight is not kBlocked: the vertices from `from` to `to`, or empty if the region does not join
/// them. It takes time in proportion to the region's edges, not to the whole graph.
/// @param[in] weights  per edge of `graph`
std::vector<int> shortest_path_within(const SurfaceGraph& graph, const std::vector<int>& region, int from, int to,
                                      const std::vector<double>& weights);

/// Two vertices approximately farthest apart along edges: the farthest vertex from `start`, then the farthest vertex
/// from that one (double sweep).
std::array<int, 2> farthest_pair(const SurfaceGraph& graph, int start = 0);

}  // namespace genusmap
