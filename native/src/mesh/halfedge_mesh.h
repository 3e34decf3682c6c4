#pragma once
// Internal: the OpenMesh type behind genusmap::HalfedgeMesh. Only .cpp files include this header.

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "genusmap/mesh/mesh.h"

namespace genusmap {

struct OpenMeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OpenMeshTriMesh = OpenMesh::TriMesh_ArrayKernelT<OpenMeshTraits>;

struct HalfedgeMesh {
  OpenMeshTriMesh mesh;  ///< vertex i and face f are the Mesh's vertex i and face f
};

/// Builds the half-edge mesh of `faces` over `positions`; throws std::logic_error if OpenMesh refuses a face
/// (the faces must already be manifold and consistently oriented).
std::shared_ptr<const HalfedgeMesh> make_halfedge_mesh(const RowMatrixX3d& positions, const RowMatrixX3i& faces);

}  // namespace genusmap
