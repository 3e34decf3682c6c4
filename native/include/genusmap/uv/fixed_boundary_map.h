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

/// Positive weights as close to the cotangent (harmonic) ones as a bijection allows: per edge and side, the weight in
/// the row of that side's vertex is the cotangent weight clamped positive, except in the rows of vertices whose
/// negative cotangent weights exceed a quarter of their positive ones (a fan of needles), which take Floater's
/// mean-value weights. Clamping such a row pulls the vertex onto a few neighbours and collapses a fan of needles to
/// nearly zero area; mean-value weights are positive too and keep a flat fan affine. `symmetric` is set to whether no
/// row took mean-value weights.
std::vector<std::array<double, 2>> positive_harmonic_weights(const Eigen::Ref<const RowMatrixX3d>& V,
                                                             const Eigen::Ref<const RowMatrixX3i>& F,
                                                             const SurfaceGraph& graph, bool& symmetric);

/// The same map with the weights given per edge and side (as interior_weights returns them). Any positive weights
/// make it a bijection onto a convex boundary (Floater). `symmetric`: w[e][0] == w[e][1] for every edge, so the
/// system is solved by Cholesky instead of LU.
RowMatrixX2d fixed_boundary_map(const SurfaceGraph& graph, const std::vector<int>& loop,
                                const Eigen::Ref<const RowMatrixX2d>& loop_uv,
                                const std::vector<std::array<double, 2>>& weights, bool symmetric);

}  // namespace genusmap
