#pragma once
/// @file mesh_booleans.h
/// The exact-geometry checks and Booleans handle removal relies on, by CGAL (Polygon Mesh Processing): whether a
/// closed surface intersects itself, the solid a positive mesh and its negatives make again (corefinement), and the
/// symmetric sampled Hausdorff distance between two surfaces. CGAL's heavy parts (corefinement, self-intersection,
/// distance) stay in this one translation unit, for compile time.

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

struct TriangleSurface {
  RowMatrixX3d positions;
  RowMatrixX3i faces;
};

/// True if two triangles of the surface that share no vertex intersect, or two that share one meet elsewhere
/// (PMP::does_self_intersect). Degenerate triangles count as intersections.
bool self_intersects(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F);

/// Two faces (rows of F) that intersect as self_intersects() defines it, the first pair CGAL finds; {-1, -1} if none.
std::array<int, 2> intersecting_faces(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F);

/// The same for a surface whose rows before `first_new` are known not to intersect each other (a surface that passed
/// the test, with faces removed and new ones appended): only the faces whose bounding boxes meet a new face's are
/// tested, so every intersecting pair with a new face in it is found, in time for the new faces' surroundings rather
/// than the whole surface (when the new faces are more than a quarter of F, everything is tested).
std::array<int, 2> intersecting_faces(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                      Eigen::Index first_new);

struct BooleanResult {
  bool ok = false;
  std::string error;  ///< why the corefinement refused or failed (empty if ok)
  TriangleSurface surface;
};

/// One step of a solid combination: a closed, outward oriented operand without self-intersections, added (union) or
/// removed (difference).
struct SolidStep {
  TriangleSurface operand;
  bool add = false;
  int part = -1;  ///< the number errors name it by (-1: its index in the steps)
};

/// The positive solid with each step applied in order. Operands may touch the solid so far along shared faces and
/// edges: corefinement with exact predicates and exact constructions (EPECK) resolves coincident faces and keeps the
/// cascade of operations robust. Steps whose operands' bounding boxes are apart commute (and steps of one kind always
/// do): such steps of one kind are applied together, in one corefinement, which gives the same solid.
BooleanResult solid_combination(const TriangleSurface& positive, const std::vector<SolidStep>& steps);

/// Symmetric Hausdorff distance between two surfaces, approximated by sampling each on a grid of spacing
/// `sample_spacing` (PMP::approximate_Hausdorff_distance, both ways, the larger). Faces both surfaces have (their
/// three corners in the same cells of a grid 1e-9 of the diagonal fine) are not sampled but count with the largest
/// distance between their corners: a Boolean's result against its input samples only where the Boolean changed it.
/// Either may be a triangle soup (duplicate faces, non-manifold edges): only its triangles count; a face with a
/// repeated corner is left out.
double hausdorff_distance(const TriangleSurface& a, const TriangleSurface& b, double sample_spacing);

}  // namespace genusmap
