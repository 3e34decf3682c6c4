#pragma once
/// @file common_mesh.h
/// One triangulation for two genus-0 surfaces, so that a morph between them is one mesh with two sets of positions.
///
/// The first surface's sphere triangulation, with every vertex of the second surface inserted where its sphere
/// point falls (after the alignment rotation): a point inside a triangle splits it in three, one on an edge splits
/// the edge, one on a vertex is that vertex. Then, inside each of the first surface's triangles, edges are flipped
/// until the inserted points are Delaunay on the sphere; the first surface's own edges are never flipped. Each
/// vertex gets the first surface's point at its sphere position (central-projection barycentrics in its triangle)
/// and the second surface's point at the rotated position. Because every common triangle lies inside one triangle
/// of the first surface and central projection keeps straight segments straight, the source positions trace the
/// first surface exactly; the target positions pass through every vertex of the second, and edges and faces whose
/// target chord strays from the second surface are split until it does not (up to a vertex budget).

#include "genusmap/morph/landmark_warp.h"
#include "genusmap/morph/sphere_locator.h"
#include "genusmap/sphere/sphere_metrics.h"

namespace genusmap {

struct CommonMeshOptions {
  /// split edges and faces whose target chord strays from the second surface by more than this fraction of its
  /// bounding-box diagonal (0: insert the second surface's vertices only)
  double tolerance = 0.001;
  int max_vertices = -1;  ///< stop refining at this many vertices (-1: four times both surfaces' vertices, plus 20000)
};

struct CommonMesh {
  RowMatrixX3i faces;             ///< oriented as the first surface's
  RowMatrixX3d sphere;            ///< unit-sphere positions in the first surface's sphere
  RowMatrixX3d source;            ///< positions on the first surface
  RowMatrixX3d target;            ///< positions on the second surface
  VectorXi source_vertex;         ///< per row: the first surface's vertex it is, or -1
  VectorXi target_vertex;         ///< per row: the second surface's vertex it is, or -1
  VectorXi source_face;           ///< per face: the first surface's triangle it lies in
  int inserted = 0;               ///< vertices of the second surface added
  int merged = 0;                 ///< vertices of the second surface that fell on a vertex already there
  int edge_splits = 0;            ///< insertions on an edge
  int skipped = 0;                ///< vertices of the second surface not inserted: any split there would be flat
  int flips = 0;                  ///< Delaunay flips after the insertions
  int refined = 0;                ///< vertices added where the target chords strayed
  SphereCertificate certificate;  ///< of the common sphere triangulation
};

/// @param[in] a, b      closed genus-0 surfaces with certified sphere maps
/// @param[in] rotation  sphere of a -> sphere of b (align_spheres)
/// @param[in] warp      optional: a's sphere point p corresponds to b's point rotation * warp.forward(p)
///                      (warp_to_landmarks); b's vertices are inserted at warp.inverse(rotation^T q)
/// Throws std::runtime_error if the common triangulation does not certify (a map that was not bijective).
CommonMesh common_mesh(const MappedSurface& a, const MappedSurface& b, const Eigen::Matrix3d& rotation,
                       const CommonMeshOptions& options = {}, const SphereWarp& warp = SphereWarp());

}  // namespace genusmap
