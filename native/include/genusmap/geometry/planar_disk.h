#pragma once
/// @file planar_disk.h
/// A triangulated planar disk whose boundary vertices come first: the template a cap is built on (the unit disk of
/// cut/fill_holes.h's disk_cap, or a polygon filled by polygon_triangulation.h).

#include "genusmap/common/types.h"

namespace genusmap {

struct DiskCap {
  RowMatrixX2d disk;   ///< positions in the plane: the boundary vertices first, then the interior
  RowMatrixX3i faces;  ///< counter-clockwise in the plane
  int boundary = 0;    ///< boundary vertices (the first rows of disk), counter-clockwise
};

}  // namespace genusmap
