#pragma once
/// @file fixed_boundary_map.h
/// Fixed-boundary disk maps (Para-Graph's shape-preserving L x = b): the boundary is pinned to a convex curve and
/// every interior vertex is placed at a weighted average of its neighbours. With positive weights and a convex
/// boundary the map is bijective (Tutte; Floater): no triangle flips. Weights: uniform (Tutte), Floater's mean-value
/// coordinates (positive for any triangulation), or cotangent (harmonic; its weights are clamped to be positive,
/// see CotanOptions, so the map is the bijective positive-weight map closest to the harmonic one).

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

enum class InteriorWeights { uniform, mean_value, cotan };
template <>
struct EnumNames<InteriorWeights> {
  static constexpr const char* option = "weights";
  static constexpr std::array<EnumName<InteriorWeights>, 3> names{{{InteriorWeights::uniform, "uniform"},
                                                                   {InteriorWeights::mean_value, "mean_value"},
                                                                   {InteriorWeights::cotan, "cotan"}}};
};

/// Per edge of `graph`, the weight w_ij for the row of vertex i = edge_vertices[e][0] (entry 0) and for the row of
/// vertex j (entry 1). Uniform and cotan weights are symmetric; mean-value weights are not.
std::vector<std::array<double, 2>> interior_weights(const Eigen::Ref<const RowMatrixX3d>& V,
                                                    const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                                    InteriorWeights weights);

/// @param[in] V, F  a disk (one component, one boundary loop); graph  its SurfaceGraph
/// @param[in] loop  the boundary loop in the faces' orientation; loop_uv  its positions (convex for a bijection)
/// @return #V by 2 UV positions; loop vertices at loop_uv
/// Throws std::runtime_error if the solve fails (a vertex not connected to the boundary).
RowMatrixX2d fixed_boundary_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                const SurfaceGraph& graph, const std::vector<int>& loop,
                                const Eigen::Ref<const RowMatrixX2d>& loop_uv, InteriorWeights weights);

}  // namespace genusmap
