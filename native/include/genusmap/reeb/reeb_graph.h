#pragma once
/// @file reeb_graph.h
/// The exact Reeb graph of a piecewise-linear scalar field on a triangulated surface, by a level-set sweep.
///
/// Only the order of the vertex values matters for the topology of the level sets, so values are replaced by their
/// ranks (ties broken by vertex index: a symbolic perturbation that makes the field generic). The critical vertices
/// are found from their links (sign changes of f - f(v) around v: interior vertices are regular with exactly two,
/// boundary vertices with exactly one). The surface is cut at one regular level between each pair of consecutive
/// critical values; each piece between two cuts holds one critical value, and its connected components are the nodes.
/// Each connected contour at a cut level is an arc joining the piece below to the piece above it. Components are
/// computed exactly: the part of a triangle between two levels is convex, hence connected, so connectivity is the
/// union, over triangles, of the elements (vertices and edge segments) each triangle has in a piece. For a closed
/// orientable component the graph has exactly g independent loops; with k boundary loops between g and 2g + k - 1.

#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct ReebArc {
  int lower = -1;                  ///< node below the contour
  int upper = -1;                  ///< node above
  int level = -1;                  ///< index of the cut level
  std::vector<int> contour_edges;  ///< the mesh edges the contour crosses, in order around it
};

/// A cycle of the Reeb graph: arcs[i] joins nodes[i] and nodes[i + 1] (cyclically); arcs.back() is the arc outside
/// the spanning tree that closes it.
struct ReebCycle {
  std::vector<int> nodes;
  std::vector<int> arcs;
};

struct ReebGraph {
  std::vector<int> vertex_rank;                 ///< per vertex: position in the (value, index) order
  std::vector<int> critical_vertices;           ///< in increasing order of value
  std::vector<int> vertex_node;                 ///< per vertex: the node (piece) containing it
  std::vector<std::vector<int>> node_vertices;  ///< per node; empty for thin pieces that contain no vertex
  std::vector<int> node_band;                   ///< per node: index of its piece between cut levels
  std::vector<ReebArc> arcs;

  int node_count() const { return static_cast<int>(node_band.size()); }
  /// independent loops: #arcs - #nodes + #connected components of the graph
  int loop_count() const;
  /// a basis of cycles: one per arc outside a breadth-first spanning tree
  std::vector<ReebCycle> cycle_basis() const;
};

/// @param[in] graph  edge adjacency of one connected surface
/// @param[in] f  #V field values (any real values; only their order is used)
ReebGraph reeb_graph(const SurfaceGraph& graph, const Eigen::VectorXd& f);

}  // namespace genusmap
