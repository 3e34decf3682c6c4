#pragma once
/// @file boundary_linking.h
/// Joining the boundaries of a connected genus-0 surface into one: the geodesic baseline links the boundary set
/// grown so far to the nearest remaining boundary by a shortest edge path, k - 1 times; and pruning of dangling seam
/// branches so the cut graph is minimal.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// @param[in] V, F, graph  the (uncut) surface
/// @param[in,out] seam  per edge: the cuts so far (the handle loops); receives the linking paths
/// @param[in] weights  per edge: path cost (kBlocked: not allowed), e.g. edge lengths
/// @return false if some boundary could not be reached
bool link_boundaries_geodesic(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                              const SurfaceGraph& graph, std::vector<char>& seam, const std::vector<double>& weights);

/// Index of the longest of `loops` (vertex cycles over V); Para-Graph's choice of the outer boundary.
size_t longest_loop(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<std::vector<int>>& loops);

/// Removes seam edges that end at a vertex with no other seam or boundary edge, repeatedly.
/// @return the number of seam edges removed
int prune_dangling_seams(const SurfaceGraph& graph, std::vector<char>& seam);

}  // namespace genusmap
