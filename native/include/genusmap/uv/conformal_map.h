#pragma once
/// @file conformal_map.h
/// Free-boundary conformal map: least-squares conformal maps (Lévy et al. 2002) in the form of Mullen et al. 2008,
/// E_C = E_D - A: the cotangent Dirichlet energy of (u, v) minus the signed UV area enclosed by the boundary, which
/// is zero exactly for a conformal map. Two boundary vertices far apart are pinned to remove the similarity
/// transformations; the rest is one sparse symmetric positive definite solve. Not guaranteed flip-free.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// @param[in] V, F  a disk; graph  its SurfaceGraph; loop  its boundary loop in the faces' orientation
/// @return #V by 2 UV positions (the pinned pair at their 3D distance, so the scale is roughly the surface's)
RowMatrixX2d conformal_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                           const SurfaceGraph& graph, const std::vector<int>& loop);

}  // namespace genusmap
