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

/// The ring between a polygon and a circle of points around it, triangulated (constrained Delaunay, CGAL, exact
/// predicates): the scaffold that keeps a free-boundary map from overlapping itself (a map that flips no triangle of
/// the chart and of this ring, whose outside is the convex circle polygon, is injective). Points on a circle are in
/// convex position, no three collinear: the ring has no sliver along its outside.
struct PolygonSurround {
  RowMatrixX2d circle;  ///< the circle's points, counter-clockwise
  RowMatrixX3i faces;   ///< counter-clockwise; vertex k < m is polygon row k, m + j is circle row j
};

/// @param[in] polygon  a simple polygon, counter-clockwise, at least 3 vertices
/// @param[in] margin   the circle's radius over half its bounding box's diagonal, less one (> 0)
/// @param[in] points   points on the circle (>= 3), evenly spaced
/// Throws std::invalid_argument if the polygon is not simple or not counter-clockwise (found by the triangulation:
/// linear-logarithmic, no quadratic test first), the margin is not positive or the points fewer than 3.
PolygonSurround triangulate_surround(const Eigen::Ref<const RowMatrixX2d>& polygon, double margin, int points);

}  // namespace genusmap
