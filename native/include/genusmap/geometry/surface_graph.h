#pragma once
/// @file surface_graph.h
/// Edge adjacency of one oriented manifold triangle mesh: unique edges, their faces, the faces' edges, the edges
/// around each vertex, and edge lengths. The shared input of the field, Reeb graph and cut algorithms.

#include <array>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

struct SurfaceGraph {
  int vertex_count = 0;
  int face_count = 0;
  std::vector<std::array<int, 2>> edge_vertices;  ///< per edge: (a, b) with a < b
  std::vector<std::array<int, 2>> edge_faces;  ///< per edge: the face running a->b and the face running b->a (-1: none)
  std::vector<std::array<int, 3>> face_edges;  ///< per face: edge of side i (corner i -> corner i+1)
  std::vector<int> vertex_edge_start;          ///< CSR offsets (#V + 1) into vertex_edges
  std::vector<int> vertex_edges;               ///< edges around each vertex
  std::vector<double> edge_length;

  int edge_count() const { return static_cast<int>(edge_vertices.size()); }
  bool is_boundary(int e) const { return edge_faces[e][0] < 0 || edge_faces[e][1] < 0; }
  int other_vertex(int e, int v) const { return edge_vertices[e][0] == v ? edge_vertices[e][1] : edge_vertices[e][0]; }
  int other_face(int e, int f) const { return edge_faces[e][0] == f ? edge_faces[e][1] : edge_faces[e][0]; }
};

/// @param[in] V  #V by 3 positions
/// @param[in] F  #F by 3 faces, manifold and consistently oriented (every edge run at most once each way)
/// Throws std::invalid_argument if an edge is run twice in the same direction or has more than two faces.
SurfaceGraph build_surface_graph(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F);

}  // namespace genusmap
