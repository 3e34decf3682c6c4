#pragma once
/// @file weld_vertices.h
/// Merging of coincident vertices (STL files and exported meshes store every triangle separately).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// Clusters vertices that lie within `distance` of each other (transitively) using a uniform grid.
/// @param[in] V  #V by 3 positions, finite (those of the vertices `only` names, if given)
/// @param[in] distance  merge radius, > 0
/// @param[out] merged  number of vertices that were merged into another one
/// @param[in] only  per vertex: 1 to weld it, 0 to leave it alone (e.g. a vertex no face uses); empty: every vertex
/// @return #V map from each vertex to the representative of its cluster (the smallest index in it)
VectorXi weld_vertices(const Eigen::Ref<const RowMatrixX3d>& V, double distance, std::int64_t& merged,
                       const std::vector<char>& only = {});

}  // namespace genusmap
