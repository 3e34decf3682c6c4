#pragma once
/// @file analyze_topology.h
/// Exact topology of a built mesh, per connected component: V, E, F, Euler characteristic, boundary loops with their
/// vertices, orientability, genus (orientable) or crosscap count (non-orientable).

#include <Eigen/Core>
#include <vector>

#include "genusmap/common/findings.h"
#include "genusmap/mesh/mesh.h"

namespace genusmap {

struct ComponentTopology {
  int index = 0;
  int vertices = 0;  ///< vertices of the repaired surface (a split non-manifold vertex counts once per fan)
  int edges = 0;
  int faces = 0;      ///< triangles
  int polygons = -1;  ///< the user's polygons these triangles come from; -1 when no polygon map was given
  /// edges of the user's polygons: the triangles' edges less the diagonals that cut a polygon into triangles (an
  /// edge between two triangles of one polygon); -1 when no polygon map was given. vertices - polygon_edges +
  /// polygons = euler_characteristic whenever each polygon's triangles are joined across its diagonals.
  int polygon_edges = -1;
  int euler_characteristic = 0;
  std::vector<std::vector<int>> boundary_loop_vertices;  ///< each loop as input vertex indices, in face order
  bool orientable = true;
  bool closed = true;
  int genus = 0;       ///< (2 - chi - b) / 2 for orientable components; -1 otherwise
  int crosscaps = -1;  ///< 2 - chi - b for non-orientable components; -1 otherwise

  int boundary_loops() const { return static_cast<int>(boundary_loop_vertices.size()); }
};

struct TopologyReport {
  std::vector<ComponentTopology> components;  ///< numbered by their first face in the user's face order
  int vertices = 0, edges = 0, faces = 0, euler_characteristic = 0, boundary_loops = 0;
  int polygons = -1, polygon_edges = -1;  ///< sums of the components' (-1 when no polygon map was given)
  int genus = 0;                          ///< sum over orientable components
  bool orientable = true;                 ///< every component orientable
  bool closed = true;                     ///< no boundary anywhere
};

/// @param[in] mesh  a mesh from build_mesh (any topology, several components, non-orientable allowed)
/// @param[in] tri_polygon  optional, #input faces: the user's polygon each input triangle belongs to
/// Throws std::logic_error if the half-edge mesh and the combinatorial surface disagree (a library bug).
TopologyReport analyze_topology(const Mesh& mesh, const VectorXi* tri_polygon = nullptr);

}  // namespace genusmap
