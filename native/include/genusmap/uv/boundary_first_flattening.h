#pragma once
/// @file boundary_first_flattening.h
/// Boundary First Flattening (Sawhney & Crane 2017) with the boundary scale factor fixed to zero: the conformal map
/// of a disk that keeps the boundary's lengths, which among conformal maps has the least area distortion in BFF's
/// sense. Steps: the scale factor u solves A u = -K inside (cotangent Laplacian A, angle defects K) with u = 0 on the
/// boundary; the boundary's new turning angles are k - dU/dn; the boundary curve is integrated from them with its
/// edge lengths, minimally rescaled so it closes; the interior is its harmonic extension. Two Cholesky solves of the
/// interior block. Not guaranteed flip-free: the caller checks.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// @param[in] V, F  a disk; graph  its SurfaceGraph; loop  its boundary loop in the faces' orientation
/// @param[in] clamp  0: exact cotangent weights; > 0: weights raised to at least clamp times their mean magnitude,
///                   which is no longer exactly conformal but avoids the flips that obtuse triangles' negative weights
///                   cause in the harmonic extension
/// @return #V by 2 UV positions (lengths along the boundary about as in 3D)
/// Throws std::runtime_error if a solve fails.
RowMatrixX2d boundary_first_flattening(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, double clamp = 0.0);

}  // namespace genusmap
