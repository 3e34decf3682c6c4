#pragma once
/// @file boundary_map.h
/// Maps the boundary loop of a disk onto a convex curve: the unit circle or the unit square, with the loop's vertices
/// spaced uniformly or by arc length. The fixed boundary of Tutte, mean-value and harmonic maps.

#include <string>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

enum class BoundaryShape { circle, square };
enum class BoundarySpacing { arc_length, uniform };

std::string to_string(BoundaryShape s);
std::string to_string(BoundarySpacing s);

/// @param[in] V  positions; loop  the boundary vertices in order (at least 3)
/// @return loop.size() by 2: the position of each loop vertex on the curve, counter-clockwise, the circle of radius
///         1 around the origin or the square [-1, 1]^2 (corners at the loop vertices nearest a quarter of the length).
/// Throws std::invalid_argument if the loop has fewer than 3 vertices.
RowMatrixX2d map_boundary(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& loop, BoundaryShape shape,
                          BoundarySpacing spacing);

}  // namespace genusmap
