#pragma once
/// @file conformal_map.h
/// Free-boundary conformal map: the spectral conformal parameterization of Mullen, Tong, Alliez & Desbrun 2008. The
/// conformal energy E_C = E_D - A (the cotangent Dirichlet energy of (u, v) minus the signed UV area enclosed by the
/// boundary, zero exactly for a conformal map; least-squares conformal maps minimise the same energy) is minimised
/// subject to x^T B x = 1 with the translations removed, B the boundary's lumped lengths: the smallest non-trivial
/// generalized eigenvector of (E_C, B), found by subspace iteration on one factorization, started from boundary first
/// flattening's map (already nearly conformal) and stopped early once the energy has settled to 1e-3 and the map is
/// verified bijective. Unlike LSCM it needs no pinned vertices, whose placement LSCM's result depends on (pinned at
/// the farthest boundary pair, LSCM folds a seamed torus). Not guaranteed flip-free.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// @param[in] V, F  a disk; graph  its SurfaceGraph; loop  its boundary loop in the faces' orientation
/// @return #V by 2 UV positions, scaled so the boundary is as long as in 3D
/// Throws std::invalid_argument for a degenerate boundary, std::runtime_error if a solve fails.
RowMatrixX2d conformal_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                           const SurfaceGraph& graph, const std::vector<int>& loop);

}  // namespace genusmap
