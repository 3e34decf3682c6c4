#pragma once
/// @file cut_open.h
/// Cutting a surface open along seam edges (each seam vertex is split into one copy per wedge between seams), and
/// checking what the result is.

#include <array>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/topology/analyze_topology.h"

namespace genusmap {

struct CutMesh {
  RowMatrixX3d positions;   ///< per vertex of the cut mesh
  RowMatrixX3i faces;       ///< the same faces, over the cut mesh's vertices
  VectorXi vertex_origin;   ///< per cut-mesh vertex: the vertex of the uncut surface
  TopologyReport topology;  ///< computed from scratch on the cut mesh by analyze_topology
  /// one connected component that is a topological disk: chi = 1 and one boundary loop
  bool is_disk() const {
    return topology.components.size() == 1 && topology.components[0].euler_characteristic == 1 &&
           topology.components[0].boundary_loops() == 1;
  }
};

/// @param[in] V, F  an oriented manifold surface; graph  its SurfaceGraph
/// @param[in] seam  per edge of graph: 1 to cut along it (boundary edges are already open)
/// @param[in] analyse  false: leave `topology` empty (for callers that only need the cut mesh)
CutMesh cut_open(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                 const SurfaceGraph& graph, const std::vector<char>& seam, bool analyse = true);

/// The pieces of the surface cut along `seam` if every one is a disk, -1 if one is not (0 for no faces), counted
/// without building the cut: per piece (faces joined across every edge the cut leaves whole), its vertices (the fans
/// of corners the seams separate), edges and faces give chi = 1. A connected orientable manifold surface with chi = 1
/// has genus 0 and one boundary loop, so this is the disk test of cut_open's mesh, piece by piece.
/// @param[in] F, graph  an oriented manifold surface and its SurfaceGraph; seam  per edge of graph: cut along it
int cut_disk_count(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph, const std::vector<char>& seam);

/// True when the surface cut along `seam` is one disk (cut_disk_count is 1).
bool cut_is_disk(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph, const std::vector<char>& seam);

/// Seam flags per edge of `graph` from vertex pairs in another numbering (the user's): an edge is a seam when its two
/// vertices copy the pair's two vertices, `origin` mapping graph vertices to that numbering. Every copy of the pair is
/// flagged (a split non-manifold edge has several).
/// Throws std::invalid_argument naming the first pair that is not an edge of the surface.
std::vector<char> seam_flags(const SurfaceGraph& graph, const VectorXi& origin,
                             const std::vector<std::array<int, 2>>& pairs);

}  // namespace genusmap
