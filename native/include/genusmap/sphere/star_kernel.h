#pragma once
/// @file star_kernel.h
/// Where a vertex may sit on the sphere so that every triangle of its star is positive: the kernel of its link.
/// The chordal triangle (p, a, b) is positive exactly when p lies in the open hemisphere p . (a x b) > 0 bounded by
/// the great circle through a and b, so the kernel is an intersection of hemispheres. Its deepest point (the
/// spherical Chebyshev centre, farthest from every one of those great circles) is equally far from three of them:
/// small stars try every triple, larger ones climb from a given point towards it.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace genusmap {

/// @param[in] link   the link edges (a, b) of the star, each oriented as in its triangle (p, a, b), on the unit sphere
/// @param[in] start  optional: a point to climb from (used above a handful of edges, or when no triple gives a kernel
///                   point); it need not be in the kernel
/// @param[out] point the deepest point found, on the unit sphere
/// @return false if no kernel point was found (the kernel is empty, or the star is too large and no start given)
bool star_kernel_point(const std::vector<std::array<Eigen::Vector3d, 2>>& link, const Eigen::Vector3d* start,
                       Eigen::Vector3d& point);

}  // namespace genusmap
