#pragma once
/// @file read_polygons.h
/// Reading mesh files (.obj, ASCII .off, .ply ascii/binary little/big endian, .stl ascii/binary) into plain polygon
/// arrays, without building a half-edge mesh: non-manifold and misoriented faces survive reading, so that build_mesh
/// can repair and report them instead of the reader dropping them. Coordinates are kept exactly as doubles (text is
/// parsed to the nearest double; PLY float and STL values are widened exactly). The readers are genusmap's own (see
/// native/src/io/format_readers.h for why, not OpenMesh's).

#include <string>

#include "genusmap/common/types.h"

namespace genusmap {

struct PolygonSoup {
  RowMatrixX3d positions;  ///< #V by 3
  VectorXi loop_vertices;  ///< the vertex indices of all polygons, one after another
  VectorXi polygon_sizes;  ///< #P: how many of loop_vertices each polygon takes
};

/// Throws std::invalid_argument, with a message naming the file and the line (text) or element (binary), if the path
/// is missing or a directory, of an unknown format, or malformed in any way: a coordinate that is not a finite number
/// in the range of a double, a face index out of range or negative, counts that disagree with the file (headers, a
/// binary STL's triangle count and its size), a truncated file, an STL facet that is not a triangle, a file without
/// vertices or faces. Binary OFF is refused. STL corners with exactly equal coordinates become one vertex.
PolygonSoup read_polygons(const std::string& path);

}  // namespace genusmap
