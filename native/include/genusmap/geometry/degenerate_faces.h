#pragma once
/// @file degenerate_faces.h
/// Faces whose three corners are collinear, decided exactly on the doubles given (CGAL's filtered predicates), and
/// their repair by edge flips. Corefinement needs every face to span a plane: on a degenerate one it may not end.

#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// The first face whose corners are collinear (two of them equal included); -1 if none.
int first_degenerate_face(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F);

struct DegenerateFlips {
  int flips = 0;
  int first = -1;       ///< the first face repaired (its row in F, or its origin when given)
  int unresolved = -1;  ///< a face still degenerate after the flips (its row in F; -1: none)
};

/// Repairs faces whose corners are collinear in any of `positions` (the same vertices in several frames, e.g. a
/// working frame and input units) with one corner strictly between the other two: the edge opposite that corner is
/// flipped, so the face and its neighbour across that edge become two triangles that split the neighbour at the
/// corner (the same point set, every vertex kept). A face with two equal corners, on a border, or whose flip would
/// duplicate an edge is left and reported in `unresolved`. F must be a consistently oriented manifold surface.
/// `origin` (optional, per row of F: the face it names, e.g. its input face) follows the flips: both triangles of a
/// flip lie in the neighbour's face and take its origin; `first` is then given as an origin.
DegenerateFlips flip_degenerate_faces(const std::vector<RowMatrixX3d>& positions, RowMatrixX3i& F,
                                      std::vector<int>* origin = nullptr);

}  // namespace genusmap
