#pragma once
/// @file build_mesh.h
/// From the user's arrays to a validated, repaired, manifold half-edge mesh.

#include <Eigen/Core>

#include "genusmap/common/types.h"
#include "genusmap/mesh/mesh.h"
#include "genusmap/mesh/validate_mesh.h"

namespace genusmap {

struct MeshBuildOptions {
  bool weld = false;            ///< merge coincident vertices before anything else
  double weld_distance = -1.0;  ///< merge radius; <= 0: 1e-6 times the bounding-box diagonal
  ValidationOptions validation; ///< strictness and zero-area tolerance
  bool halfedge = true;         ///< also build the OpenMesh half-edge mesh (internal checks of a cut skip it)
};

/// Validates, optionally welds, drops degenerate and duplicate faces, splits non-manifold edges and vertices,
/// orients every component consistently and builds the half-edge mesh. The inputs are never modified.
/// @param[in] V  #V by 3 vertex positions
/// @param[in] F  #F by 3 vertex indices into V
/// Throws std::invalid_argument with a message naming the first offending vertex or face.
Mesh build_mesh(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                const MeshBuildOptions& options = {});

}  // namespace genusmap
