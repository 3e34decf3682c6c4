#pragma once
/// @file fill_holes.h
/// Closes boundary loops of a surface with cones: one new vertex at the loop's centroid joined to each of its edges.
/// The Reeb analysis of a bordered component runs on the surface with every hole closed (its Reeb graph then has
/// exactly g loops: the holes add none, and handle loops are looked for away from the cones); unwrap closes all
/// holes but the longest of each component, for the cut and the map only.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct FilledSurface {
  RowMatrixX3d positions;  ///< the surface's vertices, then one cone vertex per closed loop, in the loops' order
  RowMatrixX3i faces;      ///< the surface's faces, then per loop its cone faces (apex last), oriented consistently
  int original_vertices = 0;
  int cones = 0;
};

/// @param[in] V, F   an oriented manifold surface
/// @param[in] loops  boundary loops to close, each as its vertices in the faces' orientation (as boundary_loops gives
///                   them); a cone face runs each loop edge against the surface's face on it
/// Throws std::invalid_argument if a loop has fewer than three vertices or a vertex that is not one of V's.
FilledSurface cap_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                        const std::vector<std::vector<int>>& loops);

/// Closes every boundary loop of `graph` (cap_holes of boundary_loops(graph)).
FilledSurface fill_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph);

}  // namespace genusmap
