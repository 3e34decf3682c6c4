#pragma once
// Shared helpers for the native tests: where the shared meshes are, and reading one into a built mesh.
#include <cstdlib>
#include <string>

#include "genusmap/io/read_polygons.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/mesh/triangulate_polygons.h"
#include "genusmap/topology/analyze_topology.h"

namespace genusmap::test {

inline std::string mesh_path(const std::string& name) {
  const char* dir = std::getenv("GENUSMAP_MESHES");
  return std::string(dir ? dir : GENUSMAP_MESH_DIR) + "/" + name;
}

struct Analysed {
  Mesh mesh;
  TopologyReport topology;
  Triangulation triangles;
  PolygonSoup soup;
};

inline Analysed analyse_file(const std::string& name, const MeshBuildOptions& options = {}) {
  Analysed a;
  a.soup = read_polygons(mesh_path(name));
  a.triangles = triangulate_polygons(a.soup.loop_vertices, a.soup.polygon_sizes);
  a.mesh = build_mesh(a.soup.positions, a.triangles.faces, options);
  a.topology = analyze_topology(a.mesh, &a.triangles.tri_polygon);
  return a;
}

inline const Finding* find_kind(const std::vector<Finding>& items, const std::string& kind) {
  for (const Finding& f : items)
    if (f.kind == kind) return &f;
  return nullptr;
}

}  // namespace genusmap::test
