#pragma once
/// @file build_mesh.h
/// From the user's arrays to a validated, repaired, manifold half-edge mesh.

#include <Eigen/Core>

#include "genusmap/common/types.h"
#include "genusmap/mesh/mesh.h"
#include "genusmap/mesh/validate_mesh.h"

namespace genusmap {

struct MeshBuildOptions {
  bool weld = false;             ///< merge coincident vertices before anything else
  double weld_distance = -1.0;   ///< merge radius; <= 0: 1e-6 times the bounding-box diagonal
  ValidationOptions validation;  ///< strictness and zero-area tolerance
  bool halfedge = true;          ///< also build the OpenMesh half-edge mesh (internal checks of a cut skip it)
};

/// The frame that centres the bounding box of the vertices F uses at the origin and scales its diagonal to 1.
/// Throws std::invalid_argument when all those vertices are at one point (the mesh has no extent).
/// @param[in] V  #V by 3 finite vertex positions; F  #F by 3 indices into V (checked by check_mesh_arrays)
Frame bounding_box_frame(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F);

/// V in `frame`: (V - centre) / scale, computed so that no step overflows for any finite V.
RowMatrixX3d to_frame(const Eigen::Ref<const RowMatrixX3d>& V, const Frame& frame);

/// Validates, optionally welds, drops degenerate and duplicate faces, splits non-manifold edges and vertices,
/// orients every component consistently and builds the half-edge mesh. The inputs are never modified. The mesh's
/// positions are in the normalised frame (see Frame); validation (the zero-area test) works in it too, so a mesh
/// gives the same result at any scale or offset.
/// @param[in] V  #V by 3 vertex positions
/// @param[in] F  #F by 3 vertex indices into V
/// Throws std::invalid_argument with a message naming the first offending vertex or face, and for a mesh with no
/// surface at all: every vertex at one point, or every face of zero area (collinear vertices).
Mesh build_mesh(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                const MeshBuildOptions& options = {});

}  // namespace genusmap
