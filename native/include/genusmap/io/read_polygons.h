#pragma once
/// @file read_polygons.h
/// Reading mesh files through OpenMesh's readers (.obj .off .ply ascii/binary .stl ascii/binary) into plain
/// polygon arrays, without building a half-edge mesh: non-manifold and misoriented faces survive reading, so that
/// build_mesh can repair and report them instead of the reader dropping them.

#include <string>

#include "genusmap/common/types.h"

namespace genusmap {

struct PolygonSoup {
  RowMatrixX3d positions;  ///< #V by 3
  VectorXi loop_vertices;  ///< the vertex indices of all polygons, one after another
  VectorXi polygon_sizes;  ///< #P: how many of loop_vertices each polygon takes
};

/// Throws std::invalid_argument if the file is missing, of an unknown format, or cannot be parsed. OBJ face lines,
/// ASCII OFF headers, counts and face lines, and PLY headers are checked before OpenMesh reads the file (its readers
/// loop, abort or exhaust memory on some corrupt files, found by tests/fuzz/fuzz_read_polygons); binary OFF is refused.
PolygonSoup read_polygons(const std::string& path);

}  // namespace genusmap
