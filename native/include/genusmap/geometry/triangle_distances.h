#pragma once
/// @file triangle_distances.h
/// Distances from points to a set of triangles: a soup (no connectivity needed), searched through an AABB tree of
/// the triangles (CGAL), so m points cost O((m + #F) log #F), not m x #F.

#include "genusmap/common/types.h"

namespace genusmap {

/// @param[in] points  m by 3
/// @param[in] V, F    the triangles; zero-area ones are left out
/// @return per point, its distance to the nearest triangle (infinity when every triangle has zero area or F is empty)
/// Throws std::invalid_argument for a face index out of range or a non-finite coordinate.
Eigen::VectorXd distances_to_triangles(const Eigen::Ref<const RowMatrixX3d>& points,
                                       const Eigen::Ref<const RowMatrixX3d>& V,
                                       const Eigen::Ref<const RowMatrixX3i>& F);

}  // namespace genusmap
