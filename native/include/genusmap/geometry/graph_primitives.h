#pragma once
/// @file graph_primitives.h
/// Queries on a SurfaceGraph that every module above geometry uses: the edge joining two vertices, the boundary
/// loops, the face components, the Euler characteristic and which vertices lie on the boundary.

#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// The edge joining vertices a and b, or -1.
int find_edge(const SurfaceGraph& graph, int a, int b);

/// The boundary loops of a manifold surface, each as its vertices in the faces' orientation, in the order of their
/// lowest vertex.
std::vector<std::vector<int>> boundary_loops(const SurfaceGraph& graph);

/// Faces joined across edges, numbered from 0 in the order of their first face: fills face_component (per face) and
/// returns how many there are.
int face_components(const SurfaceGraph& graph, std::vector<int>& face_component);

/// How many face components (faces joined across edges) there are.
int face_components(const SurfaceGraph& graph);

/// V - E + F of the whole graph (all its components together).
inline int euler_characteristic(const SurfaceGraph& graph) {
  return graph.vertex_count - graph.edge_count() + graph.face_count;
}

/// Per vertex: 1 if it is an end of a boundary edge.
std::vector<char> boundary_vertices(const SurfaceGraph& graph);

}  // namespace genusmap
