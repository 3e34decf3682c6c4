#pragma once
/// @file polygon_triangulation.h
/// A simple planar polygon filled with triangles of about a given size, its own vertices and edges kept: interior
/// points on a triangular lattice at that spacing (none closer than half of it to the polygon), joined to the polygon
/// by a constrained Delaunay triangulation (CGAL, exact predicates); the triangles inside the polygon are kept. No
/// edge joins two polygon vertices but the polygon's own edges (such a chord is split at its midpoint): a cap glued
/// into a surface along the polygon would repeat an edge the surface may have.

#include "genusmap/common/types.h"
#include "genusmap/geometry/planar_disk.h"

namespace genusmap {

/// The closed polygon's signed area (positive counter-clockwise).
double polygon_signed_area(const Eigen::Ref<const RowMatrixX2d>& polygon);

/// Whether the closed polygon's edges meet only at consecutive shared vertices (no crossing, no touching).
bool is_simple_polygon(const Eigen::Ref<const RowMatrixX2d>& polygon);

/// @param[in] polygon  a simple polygon, counter-clockwise, at least 3 vertices
/// @param[in] spacing  the interior points' spacing (> 0), e.g. the polygon's mean edge length
/// @return its vertices first (in order: boundary = polygon's rows), then the interior points; faces
///         counter-clockwise, every polygon edge an edge of exactly one face
/// Throws std::invalid_argument if the polygon is not simple or not counter-clockwise, or the spacing is not positive.
DiskCap triangulate_polygon(const Eigen::Ref<const RowMatrixX2d>& polygon, double spacing);

}  // namespace genusmap
