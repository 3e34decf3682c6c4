#pragma once
/// @file min_cut_smoothing.h
/// Lee et al.'s smoothing of a cut loop: grow a strip of faces on both sides of the loop, and replace the loop by the
/// minimum cut of the strip's dual graph between the strip's two outer sides (Boost Graph's Boykov-Kolmogorov
/// max-flow). Capacity of a dual edge crossing mesh edge E = (v1, v2) with face normals n1, n2:
///   c(E) = dihedral_weight * (1 + n1.n2 / (|n1||n2|)) / 2 + |v1 - v2| / mean edge length.
/// Deviation from Lee's eq. (1), c = cos + |v1 - v2|: the cosine is shifted to [0, 1] so that no capacity is negative
/// (a max-flow needs non-negative capacities; a crease sharper than 90 degrees would make Lee's negative), and the
/// length is divided by the mean edge length so the two terms weigh the same on any model scale. The cut prefers short
/// paths along creases, as in the paper.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct SmoothingOptions {
  int rings = 4;                 ///< strip width in vertex rings on each side of the loop (halved until two-sided)
  double dihedral_weight = 1.0;  ///< weight of the crease term against the length term
};

/// @param[in] loop  closed vertex cycle on mesh edges
/// @param[in] blocked  per edge: 1 if the new loop may not use it (polygon diagonals, existing seams)
/// @return the smoothed loop (a simple cycle homotopic to `loop` inside the strip), or `loop` itself when no
///         strip around it is two-sided or the cut is not a single cycle
std::vector<int> min_cut_smoothing(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3d>& V,
                                   const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& loop,
                                   const std::vector<char>& blocked, const SmoothingOptions& options = {});

}  // namespace genusmap
