#pragma once
/// @file edge_homology.h
/// Z2 homology of closed edge paths on a closed connected surface, in time proportional to the path. Each edge gets
/// 2g bits from a tree-cotree split (a spanning tree of the vertices, a spanning tree of the faces across the other
/// edges; the 2g edges in neither are the generators, Eppstein 2003): a generator has its own unit vector, a tree edge
/// none, and a dual-tree edge the sum of its face's other edges, from the leaves of the face tree up, so that every
/// face's boundary sums to zero. The XOR of a cycle's edges is then its homology class: zero exactly when the cycle
/// bounds.
///
/// HomologySpan keeps the span of the classes of every cycle of a growing graph of loops L. A closed curve disjoint
/// from L cuts the surface cut along L into two parts exactly when its class lies in that span (the curve bounds
/// relative to the boundary of S cut along L, and H1(S cut along L, boundary) is H1(S, L)).

#include <cstdint>
#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct EdgeHomology {
  int genus = 0;
  int words = 0;               ///< 64-bit words per class (2 * genus bits)
  std::vector<uint64_t> bits;  ///< edge e: words words from e * words
  const uint64_t* of(int e) const { return bits.data() + static_cast<size_t>(e) * static_cast<size_t>(words); }
};

/// Throws std::invalid_argument unless the graph is a closed connected surface.
EdgeHomology edge_homology(const SurfaceGraph& graph);

class HomologySpan {
 public:
  /// @param[in] graph, homology  the surface's graph and its edge_homology; both must outlive this object
  HomologySpan(const SurfaceGraph& graph, const EdgeHomology& homology);
  /// Adds the edges (of the surface's graph) of a loop to L; a loop through vertices of L closes more cycles of L,
  /// whose classes join the span too.
  void add(const std::vector<int>& edges);
  /// Whether the class of the closed path `edges` lies in the span of L's cycles.
  bool spans(const std::vector<int>& edges) const;
  /// Whether the surface cut along L and the simple closed path `cycle` (its vertices; edges[i] joins cycle[i] to
  /// the next) has no more parts than cut along L alone: every cycle the path closes in the union graph (the whole
  /// path, or its arcs between the vertices it shares with L) has a class independent of L's and of each other's. A
  /// cut surface has 1 + dim ker(H1(graph) -> H1(surface)) parts. The path may share vertices with L, not edges.
  bool keeps_parts(const std::vector<int>& cycle, const std::vector<int>& edges) const;
  /// Whether the surface cut along L is connected (L's cycles have independent classes).
  bool connected() const { return cycles_ == rank(); }
  /// Dimension of the span.
  int rank() const { return static_cast<int>(span_.pivots.size()); }
  void clear();

 private:
  // Reduced row echelon vectors over Z2: vectors[i] has bit pivots[i], which no other vector has.
  struct Z2Basis {
    std::vector<std::vector<uint64_t>> vectors;
    std::vector<int> pivots;
    bool reduce(std::vector<uint64_t>& v) const;  // v minus its part in the span; true if that leaves nothing
    bool insert(std::vector<uint64_t> v);         // false if v is in the span already
  };
  void join(int a, int b, int edge);  // adds edge a-b of a loop to the forest, or its cycle's class to the span
  uint64_t* potential(int v) { return potential_.data() + static_cast<size_t>(v) * static_cast<size_t>(h_->words); }

  const SurfaceGraph* g_;
  const EdgeHomology* h_;
  Z2Basis span_;  // of the classes of L's cycles
  // L as a forest of vertices: per vertex its component's root (-1: not in L), the class of the forest path from the
  // root, and per root its vertices
  std::vector<int> parent_;
  std::vector<uint64_t> potential_;
  std::vector<std::vector<int>> members_;
  int cycles_ = 0;  // cycles L's edges closed: the dimension of L's cycle space
};

}  // namespace genusmap
