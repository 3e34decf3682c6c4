#pragma once
// Shared helpers for the native tests: where the shared meshes are, reading one into a built mesh, and the surface of
// a union of voxels (generated shapes of any genus), and subdivided polyhedra on the unit sphere.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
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

/// Midpoint subdivision of a triangulated unit sphere, new points pushed onto the sphere.
inline void subdivide_on_sphere(RowMatrixX3d& V, RowMatrixX3i& F) {
  std::map<std::pair<int, int>, int> middle;
  std::vector<Eigen::Vector3d> points;
  for (Eigen::Index v = 0; v < V.rows(); ++v) points.emplace_back(V.row(v));
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = middle.find(key);
    if (it != middle.end()) return it->second;
    points.push_back((points[static_cast<size_t>(a)] + points[static_cast<size_t>(b)]).normalized());
    return middle[key] = static_cast<int>(points.size()) - 1;
  };
  RowMatrixX3i out(4 * F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int a = F(f, 0), b = F(f, 1), c = F(f, 2);
    const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
    out.row(4 * f) << a, ab, ca;
    out.row(4 * f + 1) << ab, b, bc;
    out.row(4 * f + 2) << ca, bc, c;
    out.row(4 * f + 3) << ab, bc, ca;
  }
  V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = points[i];
  F = out;
}

inline void octahedron_sphere(int levels, RowMatrixX3d& V, RowMatrixX3i& F) {
  V.resize(6, 3);
  V << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  F.resize(8, 3);
  F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  for (int i = 0; i < levels; ++i) subdivide_on_sphere(V, F);
}

inline void icosahedron_sphere(int levels, RowMatrixX3d& V, RowMatrixX3i& F) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  V.resize(12, 3);
  V << -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t,
      0, 1;
  V.rowwise().normalize();
  F.resize(20, 3);
  F << 0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4,
      2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1;
  for (int i = 0; i < levels; ++i) subdivide_on_sphere(V, F);
}

/// The point at geodesic radius r from the centre c in direction theta of the frame (e1, e2).
inline Eigen::Vector3d polar_point(const Eigen::Vector3d& c, double r, double theta) {
  const Eigen::Vector3d e1 = c.unitOrthogonal(), e2 = c.cross(e1);
  return std::cos(r) * c + std::sin(r) * (std::cos(theta) * e1 + std::sin(theta) * e2);
}

/// A closed curve of n points about c with radius r(theta), counter-clockwise or clockwise.
inline std::vector<Eigen::Vector3d> polar_curve(const Eigen::Vector3d& c, int n, const std::function<double(double)>& r,
                                                bool clockwise = false) {
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * M_PI * k / n * (clockwise ? -1.0 : 1.0) + 0.1;
    out.push_back(polar_point(c, r(theta), theta));
  }
  return out;
}

}  // namespace genusmap::test
