#pragma once
// Shared helpers for the native tests: where the shared meshes are, reading one into a built mesh, and the surface of
// a union of voxels (generated shapes of any genus).
#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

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

using Cell = std::array<int, 3>;

// The boundary of a union of unit cubes, outward, each quad split into two triangles; `open` drops the quads of the
// lowest z plane inside [0, open) x [0, open), which opens one window in it.
inline std::pair<RowMatrixX3d, RowMatrixX3i> voxel_surface(const std::set<Cell>& cells, int open = 0) {
  std::map<Cell, int> index;
  std::vector<Cell> points;
  std::vector<std::array<int, 3>> tris;
  int low = 1 << 30;
  for (const Cell& c : cells) low = std::min(low, c[2]);
  auto vertex = [&](const Cell& p) {
    auto [it, fresh] = index.insert({p, static_cast<int>(points.size())});
    if (fresh) points.push_back(p);
    return it->second;
  };
  for (const Cell& c : cells)
    for (int axis = 0; axis < 3; ++axis)
      for (int side = 0; side < 2; ++side) {
        Cell n = c;
        n[axis] += side ? 1 : -1;
        if (cells.count(n)) continue;
        const int u = (axis + 1) % 3, w = (axis + 2) % 3;  // (u, w, axis) right-handed
        if (open > 0 && axis == 2 && side == 0 && c[2] == low && c[0] < open && c[1] < open) continue;
        std::array<int, 4> q;
        const int du[4] = {0, 1, 1, 0}, dw[4] = {0, 0, 1, 1};
        for (int k = 0; k < 4; ++k) {
          Cell p = c;
          p[axis] += side;
          p[u] += du[k];
          p[w] += dw[k];
          q[k] = vertex(p);
        }
        if (!side) std::swap(q[1], q[3]);  // face looks along -axis
        tris.push_back({q[0], q[1], q[2]});
        tris.push_back({q[0], q[2], q[3]});
      }
  RowMatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i)
    V.row(static_cast<Eigen::Index>(i)) << points[i][0], points[i][1], points[i][2];
  RowMatrixX3i F(static_cast<Eigen::Index>(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) F.row(static_cast<Eigen::Index>(i)) << tris[i][0], tris[i][1], tris[i][2];
  return {V, F};
}

}  // namespace genusmap::test
