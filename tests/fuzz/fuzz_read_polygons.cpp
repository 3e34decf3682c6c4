// libFuzzer: arbitrary bytes as a mesh file of each format through genusmap's readers. Only std::invalid_argument may
// come out, and what is read must be sound: finite coordinates, every polygon's indices within the vertices.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "genusmap/io/read_polygons.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* extensions[] = {".off", ".obj", ".ply", ".stl"};
  const std::string path = "/tmp/genusmap-fuzz-" + std::to_string(getpid()) + extensions[data[0] % 4];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const genusmap::PolygonSoup soup = genusmap::read_polygons(path);
    if (soup.positions.rows() == 0 || soup.polygon_sizes.size() == 0 || !soup.positions.allFinite()) __builtin_trap();
    long corners = 0;
    for (Eigen::Index p = 0; p < soup.polygon_sizes.size(); ++p) corners += soup.polygon_sizes[p];
    if (corners != soup.loop_vertices.size()) __builtin_trap();
    for (Eigen::Index c = 0; c < soup.loop_vertices.size(); ++c)
      if (soup.loop_vertices[c] < 0 || soup.loop_vertices[c] >= soup.positions.rows()) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  std::remove(path.c_str());
  return 0;
}
