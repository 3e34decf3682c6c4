#pragma once
/// @file boundary_map.h
/// Maps the boundary loop of a disk onto a convex curve: the unit circle or the unit square, with the loop's vertices
/// spaced uniformly or by arc length. The fixed boundary of Tutte, mean-value and harmonic maps.

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/types.h"

namespace genusmap {

/// The convex curve the boundary is pinned to (option "boundary").
enum class BoundaryShape { circle, square };
template <>
struct EnumNames<BoundaryShape> {
  static constexpr const char* option = "boundary";
  static constexpr std::array<EnumName<BoundaryShape>, 2> names{
      {{BoundaryShape::circle, "circle"}, {BoundaryShape::square, "square"}}};
};

/// How the boundary vertices are spaced along the curve (option "spacing").
enum class BoundarySpacing { arc_length, uniform };
template <>
struct EnumNames<BoundarySpacing> {
  static constexpr const char* option = "spacing";
  static constexpr std::array<EnumName<BoundarySpacing>, 2> names{
      {{BoundarySpacing::arc_length, "arc_length"}, {BoundarySpacing::uniform, "uniform"}}};
};

/// @param[in] V  positions; loop  the boundary vertices in order (at least 3)
/// @return loop.size() by 2: the position of each loop vertex on the curve, counter-clockwise, the circle of radius
///         1 around the origin or the square [-1, 1]^2 (corners at the loop vertices nearest a quarter of the length).
/// Throws std::invalid_argument if the loop has fewer than 3 vertices.
RowMatrixX2d map_boundary(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& loop, BoundaryShape shape,
                          BoundarySpacing spacing);

}  // namespace genusmap
