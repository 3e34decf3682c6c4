#pragma once
/// @file triangulate_polygons.h
/// Fan triangulation of polygons, keeping the map from each triangle back to its polygon.

#include <cstdint>

#include "genusmap/common/types.h"

namespace genusmap {

struct Triangulation {
  RowMatrixX3i faces;        ///< #T by 3
  VectorXi tri_polygon;      ///< #T: polygon index of each triangle
  std::int64_t skipped = 0;  ///< polygons with fewer than three vertices (no triangle made)
  std::int64_t first_skipped = -1;
};

/// A k-gon (v0 ... vk-1) becomes the k-2 triangles (v0, vi, vi+1). Topology (chi, boundaries, genus) is that of the
/// polygon mesh; geometry of non-convex polygons may fold, which later stages check.
/// @param[in] loop_vertices  all polygon vertex indices, concatenated
/// @param[in] polygon_sizes  #P sizes; must sum to loop_vertices.size() (throws std::invalid_argument otherwise)
Triangulation triangulate_polygons(const Eigen::Ref<const VectorXi>& loop_vertices,
                                   const Eigen::Ref<const VectorXi>& polygon_sizes);

}  // namespace genusmap
