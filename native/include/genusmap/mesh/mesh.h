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

/// The normalised frame every algorithm works in: positions = (input - centre) / scale, where centre is the centre of
/// the bounding box of the vertices the faces use and scale its diagonal, so the mesh the algorithms see has a
/// bounding-box diagonal of 1 whatever the input's units (1e-300 or 1e200 alike). Lengths and areas computed on the
/// normalised positions are reported in input units through length() and area().
struct Frame {
  Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
  double half_diagonal = 0.5;  ///< half the scale: finite for every finite input (the scale itself may overflow)

  double scale() const { return 2.0 * half_diagonal; }
  double length(double normalised) const { return normalised * half_diagonal * 2.0; }
  double area(double normalised) const { return normalised * half_diagonal * half_diagonal * 4.0; }
};

struct Mesh {
  RowMatrixX3d positions;  ///< per split vertex, in the normalised frame (surface.vertex_origin maps back to the input)
  Frame frame;             ///< positions = (input - frame.centre) / frame.scale()
  ManifoldSurface surface;  ///< faces, maps to the input, gluing, components, orientability
  Findings findings;        ///< repairs, warnings and timings of the build
  int input_vertex_count = 0;
  int input_face_count = 0;
  /// per input vertex: the input vertex it was welded into (the smallest index of its cluster; itself if not welded)
  VectorXi welded_to;
  std::shared_ptr<const HalfedgeMesh> halfedge;  ///< the same faces as a half-edge mesh (null if not requested)

  int vertex_count() const { return static_cast<int>(positions.rows()); }
  int face_count() const { return static_cast<int>(surface.faces.rows()); }
};

}  // namespace genusmap
