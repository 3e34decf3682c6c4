#pragma once
/// @file progressive_start.h
/// A first map of a closed genus-0 surface onto the unit sphere built coarse to fine (after Praun and Hoppe 2003),
/// which neither a long limb nor many of them can crowd. The surface is simplified by half-edge collapses down to a
/// tetrahedron (short edges between low-valence vertices first, so the coarse levels grow no hubs; each collapse
/// keeps the surface a manifold: OpenMesh's link condition); the tetrahedron sits on the sphere as a regular one;
/// then the collapses are undone in reverse order, each vertex put back at the deepest point of its star's kernel
/// (star_kernel) and its neighbourhood centred in their own stars, so every triangle stays positive and as round
/// as its neighbours allow at every level: each level is a bijection by construction. The map spreads the surface
/// over the sphere by its vertices, not by a conformal factor; the refinement that follows brings the shapes back.
/// (Praun and Hoppe also relax every level on their stretch energy. Relaxing the coarse levels, whose triangles span
/// far-apart vertices of the surface, thinned the stars here instead, and is not done.)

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
