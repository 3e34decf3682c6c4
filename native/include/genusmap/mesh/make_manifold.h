#pragma once
/// @file make_manifold.h
/// Turns a triangle soup with shared indices into a manifold, consistently oriented surface description:
/// non-manifold edges (more than two faces) are split so each face keeps its own copy, vertices whose faces form
/// several fans are split into one vertex per fan, and faces are flipped so that every glued edge is traversed in
/// opposite directions by its two faces. Splitting can leave two loose face-edges between the same two (split)
/// vertices; those are glued, and faces still on an edge with three or more loose copies are cut loose entirely, so
/// the result is always a 2-manifold. Non-orientable components are detected (an orientation conflict on a glued
/// edge) and kept whole for the topology, but cut along the conflicting edges for the half-edge mesh.
/// Orientation is grown from each component's first face preferring edges that need no flip, so the faces that get
/// flipped are the ones that disagree with their neighbourhood, and each component keeps the orientation most of
/// its faces had.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "genusmap/common/findings.h"
#include "genusmap/common/types.h"

namespace genusmap {

/// Edge `i` of face `f` runs from corner (f, i) to corner (f, (i+1) % 3) in the *input* orientation.
/// Face-edge ids and corner ids are 3 * f + i.
struct ManifoldSurface {
  RowMatrixX3i faces;      ///< #F by 3: oriented faces over the split vertices (cut along orientation conflicts)
  VectorXi vertex_origin;  ///< per split vertex: the input vertex it copies
  VectorXi face_origin;    ///< per face: the input face it comes from
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 1> face_flipped;  ///< per face: 1 if its orientation was reversed
  RowMatrixX3i mate;  ///< per face-edge (input orientation): the glued face-edge id, or -1 on the boundary
  RowMatrixX3i surface_corner_vertex;  ///< per corner (input order): vertex of the true surface (conflicts glued)
  VectorXi surface_vertex_origin;      ///< per true-surface vertex: the input vertex
  VectorXi face_component;             ///< per face: connected component id, numbered by first face
  std::vector<std::uint8_t> component_orientable;  ///< per component
  std::int64_t nonmanifold_edges = 0;              ///< input edges with more than two faces
  std::int64_t nonmanifold_vertices = 0;           ///< input vertices whose faces form more than one fan
  std::int64_t conflict_edges = 0;  ///< glued edges with an orientation conflict (non-orientable components)
  std::int64_t flipped_faces = 0;
  std::int64_t isolated_faces = 0;  ///< faces cut loose from all neighbours (edges that stay non-manifold)
  std::int64_t halfedge_edges = 0;  ///< edges of the half-edge mesh (the surface cut along conflicts)

  int component_count() const { return static_cast<int>(component_orientable.size()); }
  int surface_vertex_count() const { return static_cast<int>(surface_vertex_origin.size()); }
};

/// @param[in] F  #F by 3 vertex indices, every face with three distinct vertices and no two faces with the same
///               vertex set (see select_valid_faces)
/// @param[in] face_origin  #F: input face index of each row of F (for messages)
/// @param[in,out] findings  receives one repair per kind of change made
ManifoldSurface make_manifold(const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& face_origin, Findings& findings);

}  // namespace genusmap
