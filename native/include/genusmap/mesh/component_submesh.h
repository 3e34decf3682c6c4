#pragma once
/// @file component_submesh.h
/// One connected component of a built mesh as its own compact arrays.

#include "genusmap/mesh/mesh.h"

namespace genusmap {

struct Submesh {
  RowMatrixX3d positions;  ///< local vertices
  RowMatrixX3i faces;      ///< local faces over local vertices (the mesh's repaired orientation)
  VectorXi mesh_vertex;    ///< per local vertex: the Mesh vertex
  VectorXi mesh_face;      ///< per local face: the Mesh face
};

/// @param[in] component  index into mesh.surface components
Submesh component_submesh(const Mesh& mesh, int component);

}  // namespace genusmap
