#pragma once
/// @file fill_holes.h
/// Closes every boundary loop of a surface with a cone (one new vertex at the loop's centroid). The Reeb analysis of
/// a bordered component runs on the closed surface: its Reeb graph then has exactly g loops (the holes add none),
/// and handle loops are looked for away from the cones.

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct FilledSurface {
  RowMatrixX3d positions;  ///< the surface's vertices, then one cone vertex per boundary loop
  RowMatrixX3i faces;      ///< the surface's faces, then the cone faces (oriented consistently)
  int original_vertices = 0;
  int cones = 0;
};

FilledSurface fill_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph);

}  // namespace genusmap
