#pragma once
/// @file handle_loops.h
/// One closed loop per Reeb-graph cycle, on mesh edges:
/// - Lee et al.: a representative vertex per step of the cycle (the one nearest the handle's centroid), joined to
///   the next one by a shortest path inside the node between them (Dijkstra). Deviation: the representatives are
///   taken on the cycle's arcs (contours) rather than inside its nodes, because with an exact Reeb graph two arcs
///   of a cycle can join the same pair of nodes (a torus: split below, merge above); paths between node
///   representatives would then run the same way twice, while paths between arc representatives go up one side of
///   the handle and down the other;
/// - Para-Graph: the meridian, an iso-contour of the field on the arc that closes the cycle, snapped to the edges just
///   below it.
/// and the checks every loop must pass: it is a simple cycle of mesh edges and cutting it (with the loops already
/// cut) keeps the surface connected.

#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/reeb/reeb_graph.h"

namespace genusmap {

/// Edge ids of a closed vertex cycle (v0 v1 ... vk-1, back to v0); throws std::logic_error if two consecutive
/// vertices are not joined by an edge.
std::vector<int> cycle_edges(const SurfaceGraph& graph, const std::vector<int>& cycle);

/// Splits a closed walk (v0 ... vk-1, back to v0; consecutive vertices adjacent) into simple cycles, longest first.
std::vector<std::vector<int>> simple_cycles(const std::vector<int>& closed_walk);

/// Replaces every step of the closed walk that is not an allowed edge (weights[e] == kBlocked, or no edge) by a
/// shortest allowed path. Returns an empty walk if some step cannot be routed.
std::vector<int> route_on_allowed_edges(const SurfaceGraph& graph, const std::vector<int>& closed_walk,
                                        const std::vector<double>& weights);

/// True if cutting along `seam` (per edge) plus the edges of `cycle` leaves the faces connected.
bool keeps_connected(const SurfaceGraph& graph, const std::vector<char>& seam, const std::vector<int>& cycle);

/// Lee et al.'s closed walk for a Reeb cycle.
std::vector<int> lee_loop_walk(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3d>& V,
                               const ReebGraph& reeb, const ReebCycle& cycle, const std::vector<double>& weights);

/// Para-Graph's meridian: the contour of `arc`, snapped to the edges on its lower side. Empty if the contour is open.
std::vector<int> meridian_walk(const SurfaceGraph& graph, const ReebGraph& reeb, const ReebArc& arc);

/// Length of a closed vertex cycle.
double cycle_length(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& cycle);

}  // namespace genusmap
