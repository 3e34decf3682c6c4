#pragma once
// Internal to the uv module: a conformal map of a disk that is verified bijective, the automatic method's preferred
// start for the flip-free refinement (and the map a chart's cones are checked with).

#include <string>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap::uv_internal {

// Boundary first flattening with exact cotangent weights, or, where obtuse triangles make that flip, with weights
// clamped positive, each with the area-balanced boundary scale of `balance_steps` conjugate-gradient steps (then half
// of it, then none); kept only if verified bijective (no flipped triangle and a simple boundary polygon, so degree 1
// everywhere). Empty if none is. `name` says which; `vertex_rank` orders the factorization and `lent`, a factorization
// of the exact interior block, replaces it (see BoundaryFirstFlattening).
RowMatrixX2d bijective_conformal_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, int balance_steps,
                                       std::string* name = nullptr, const std::vector<int>& vertex_rank = {},
                                       const LentFactor* lent = nullptr);

}  // namespace genusmap::uv_internal
