#pragma once
/// @file punctured_surface.h
/// A closed surface with the open stars of some vertices removed, as its own arrays: the domain the sphere starts map
/// to the plane (one puncture: a disk) or to a cylinder (two: an annulus).

#include <Eigen/Core>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

struct PuncturedSurface {
  RowMatrixX3d V;
  RowMatrixX3i F;
  std::vector<int> local;     ///< per surface vertex: its vertex here, -1 for a puncture
  std::vector<int> surface;   ///< per vertex here: the surface's vertex
  double removed_area = 0.0;  ///< of the removed faces (the punctures' stars)
  double total_area = 0.0;    ///< of all the surface's faces
};

/// The surface without the punctures and every face that touches one.
PuncturedSurface puncture_surface(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                  const std::vector<int>& punctures);

}  // namespace genusmap
