#pragma once
/// @file mesh.h
/// The library's mesh: the repaired manifold surface, its positions, the half-edge mesh (OpenMesh, kept private
/// to the .cpp files) and what building it found.

#include <memory>

#include "genusmap/common/findings.h"
#include "genusmap/common/types.h"
#include "genusmap/mesh/make_manifold.h"

namespace genusmap {

struct HalfedgeMesh;  // OpenMesh triangle mesh; defined in native/src/mesh/halfedge_mesh.h

struct Mesh {
  RowMatrixX3d positions;   ///< per split vertex (surface.vertex_origin maps back to the input)
  ManifoldSurface surface;  ///< faces, maps to the input, gluing, components, orientability
  Findings findings;        ///< repairs, warnings and timings of the build
  int input_vertex_count = 0;
  int input_face_count = 0;
  std::shared_ptr<const HalfedgeMesh> halfedge;  ///< the same faces as a half-edge mesh (null if not requested)

  int vertex_count() const { return static_cast<int>(positions.rows()); }
  int face_count() const { return static_cast<int>(surface.faces.rows()); }
};

}  // namespace genusmap
