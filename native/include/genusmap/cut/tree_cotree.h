#pragma once
/// @file tree_cotree.h
/// The guaranteed cut graph (Eppstein's tree-cotree idea, as in Erickson and Har-Peled): a spanning tree of the dual
/// graph chosen to cross the longest edges (Kruskal, Boost Graph); the edges it does not cross cut the surface into
/// exactly that tree of faces, a disk; dangling branches are pruned so the seams are short and minimal.

#include <vector>

#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

/// @param[in] blocked  per edge: 1 if it may not become a seam (it is always crossed by the dual tree)
/// @return per edge: 1 for a seam
std::vector<char> tree_cotree_cut(const SurfaceGraph& graph, const std::vector<char>& blocked);

}  // namespace genusmap
