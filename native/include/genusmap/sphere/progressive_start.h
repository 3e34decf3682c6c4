#pragma once
/// @file progressive_start.h
/// A first map of a closed genus-0 surface onto the unit sphere built coarse to fine (Praun and Hoppe 2003), which
/// neither a long limb nor many of them can crowd: the surface is simplified by half-edge collapses (shortest edge
/// first, each keeping the surface a manifold: OpenMesh's link condition) down to a tetrahedron, which sits on the
/// sphere as a regular one; then the collapses are undone in reverse order, each new vertex placed at the deepest
/// point of its star's kernel (star_kernel), so every triangle stays positive at every level, and every time the
/// vertex count has doubled the current level is relaxed on the symmetric Dirichlet energy (sphere_refinement),
/// which spreads the area evenly from the coarse levels up. Each level is a certified bijection by construction.

#include <Eigen/Core>

#include "genusmap/common/progress.h"
#include "genusmap/common/types.h"

namespace genusmap {

struct ProgressiveOptions {
  Progress progress;
};

/// @param[in] V, F  a closed genus-0 surface (one component, consistently oriented)
/// @return per vertex its position on the unit sphere
/// Throws std::invalid_argument if the surface is not a closed genus-0 manifold, std::runtime_error if a vertex found
/// no place in its star (not expected: a kernel point exists next to the vertex it was collapsed into).
RowMatrixX3d progressive_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const ProgressiveOptions& options = {});

}  // namespace genusmap
