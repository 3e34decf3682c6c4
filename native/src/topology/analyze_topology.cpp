#include "genusmap/topology/analyze_topology.h"

#include <algorithm>
#include <array>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "genusmap/topology/polygon_numbering.h"
#include "mesh/halfedge_mesh.h"

namespace genusmap {
namespace {

inline int next3(int i) { return i == 2 ? 0 : i + 1; }

// Boundary loops of the true surface. Every boundary vertex of a manifold surface has exactly two boundary sides,
// so the loops are the cycles of the graph of boundary sides. Sides are walked in the direction of their face's
// final orientation, so for orientable components each loop follows the faces' orientation.
void collect_boundary_loops(const ManifoldSurface& s, std::vector<ComponentTopology>& components) {
  const int m = static_cast<int>(s.faces.rows());
  const int n = s.surface_vertex_count();
  // up to two boundary sides per surface vertex
  std::vector<std::array<int, 2>> sides(static_cast<size_t>(n), {-1, -1});
  for (int x = 0; x < 3 * m; ++x) {
    if (s.mate(x / 3, x % 3) >= 0) continue;
    for (int end : {x % 3, next3(x % 3)}) {
      const int v = s.surface_corner_vertex(x / 3, end);
      auto& slot = sides[v];
      if (slot[0] < 0)
        slot[0] = x;
      else if (slot[1] < 0)
        slot[1] = x;
      else
        throw std::logic_error("internal error: surface vertex " + std::to_string(v) +
                               " has more than two boundary edges after the manifold repair");
    }
  }
  std::vector<char> used(static_cast<size_t>(3 * m), 0);
  for (int start = 0; start < 3 * m; ++start) {
    if (s.mate(start / 3, start % 3) >= 0 || used[start]) continue;
    std::vector<int> loop;
    int x = start;
    // oriented endpoints of side x
    auto ends = [&](int side) {
      const int f = side / 3, i = side % 3;
      int a = s.surface_corner_vertex(f, i), b = s.surface_corner_vertex(f, next3(i));
      if (s.face_flipped[f]) std::swap(a, b);
      return std::pair<int, int>(a, b);
    };
    int v = ends(x).first;
    while (true) {
      used[x] = 1;
      const auto [a, b] = ends(x);
      loop.push_back(s.surface_vertex_origin[v]);
      const int w = (v == a) ? b : a;
      const auto& at = sides[w];
      const int y = at[0] == x ? at[1] : at[0];
      if (y < 0) throw std::logic_error("internal error: open boundary chain at surface vertex " + std::to_string(w));
      v = w;
      x = y;
      if (x == start) break;
      if (used[x]) throw std::logic_error("internal error: boundary walk revisited an edge");
    }
    components[s.face_component[start / 3]].boundary_loop_vertices.push_back(std::move(loop));
  }
}

// Per component: its index, orientability, face and vertex counts; per component its boundary face sides.
std::vector<int> count_elements(const ManifoldSurface& s, TopologyReport& report) {
  const int m = static_cast<int>(s.faces.rows());
  const int c_count = s.component_count();
  report.components.resize(static_cast<size_t>(c_count));
  std::vector<int> boundary_sides(static_cast<size_t>(c_count), 0);
  for (int c = 0; c < c_count; ++c) {
    report.components[c].index = c;
    report.components[c].orientable = s.component_orientable[c] != 0;
  }
  for (int f = 0; f < m; ++f) {
    const int c = s.face_component[f];
    ++report.components[c].faces;
    for (int i = 0; i < 3; ++i) boundary_sides[c] += s.mate(f, i) < 0;
  }
  std::vector<int> vertex_component(static_cast<size_t>(s.surface_vertex_count()), -1);
  for (int f = 0; f < m; ++f)
    for (int i = 0; i < 3; ++i) vertex_component[s.surface_corner_vertex(f, i)] = s.face_component[f];
  for (int c : vertex_component) ++report.components[c].vertices;
  return boundary_sides;
}

// The user's polygons per component; returns per component its triangulation diagonals: glued face-edges whose two
// triangles come from the same polygon (each counted from its lower side).
std::vector<int> count_polygons(const ManifoldSurface& s, const VectorXi& tri_polygon, TopologyReport& report) {
  const int m = static_cast<int>(s.faces.rows());
  std::vector<std::pair<int, int>> polygon_of(static_cast<size_t>(m));  // (component, polygon)
  for (int f = 0; f < m; ++f) polygon_of[f] = {s.face_component[f], tri_polygon[s.face_origin[f]]};
  std::sort(polygon_of.begin(), polygon_of.end());
  polygon_of.erase(std::unique(polygon_of.begin(), polygon_of.end()), polygon_of.end());
  for (auto& c : report.components) c.polygons = c.polygon_edges = 0;
  for (const auto& [c, p] : polygon_of) ++report.components[c].polygons;
  report.polygons = static_cast<int>(polygon_of.size());
  report.polygon_edges = 0;
  std::vector<int> diagonals(static_cast<size_t>(s.component_count()), 0);
  for (int x = 0; x < 3 * m; ++x) {
    const int y = s.mate(x / 3, x % 3);
    if (y > x && tri_polygon[s.face_origin[x / 3]] == tri_polygon[s.face_origin[y / 3]])
      ++diagonals[s.face_component[x / 3]];
  }
  return diagonals;
}

// Edges, Euler characteristic, genus or crosscaps per component, and the totals.
void classify_components(const std::vector<int>& boundary_sides, const std::vector<int>* diagonals,
                         TopologyReport& report) {
  for (size_t c = 0; c < report.components.size(); ++c) {
    ComponentTopology& t = report.components[c];
    t.edges = (3 * t.faces + boundary_sides[c]) / 2;
    t.euler_characteristic = t.vertices - t.edges + t.faces;
    if (diagonals) t.polygon_edges = t.edges - (*diagonals)[c];
    t.closed = t.boundary_loop_vertices.empty();
    const int defect = 2 - t.euler_characteristic - t.boundary_loops();
    if (t.orientable) {
      if (defect < 0 || defect % 2 != 0)
        throw std::logic_error("internal error: component " + std::to_string(c) +
                               " is orientable but 2 - chi - b = " + std::to_string(defect) + " is not even");
      t.genus = defect / 2;
    } else {
      t.genus = -1;
      t.crosscaps = defect;
    }
    report.vertices += t.vertices;
    report.edges += t.edges;
    report.faces += t.faces;
    if (diagonals) report.polygon_edges += t.polygon_edges;
    report.euler_characteristic += t.euler_characteristic;
    report.boundary_loops += t.boundary_loops();
    if (t.orientable) report.genus += t.genus;
    report.orientable = report.orientable && t.orientable;
    report.closed = report.closed && t.closed;
  }
}

// The half-edge mesh is the true surface cut along orientation conflicts: its counts must match the report's.
void cross_check(const Mesh& mesh, const TopologyReport& report) {
  if (!mesh.halfedge) return;
  const OpenMeshTriMesh& om = mesh.halfedge->mesh;
  const auto expected_edges = static_cast<size_t>(mesh.surface.halfedge_edges);
  if (om.n_faces() != static_cast<size_t>(report.faces) ||
      om.n_vertices() != static_cast<size_t>(mesh.vertex_count()) || om.n_edges() != expected_edges) {
    std::ostringstream t;
    t << "internal error: half-edge mesh (V=" << om.n_vertices() << ", E=" << om.n_edges() << ", F=" << om.n_faces()
      << ") disagrees with the surface (V=" << mesh.vertex_count() << ", E=" << expected_edges << ", F=" << report.faces
      << ")";
    throw std::logic_error(t.str());
  }
}

}  // namespace

TopologyReport analyze_topology(const Mesh& mesh, const VectorXi* tri_polygon) {
  const ManifoldSurface& s = mesh.surface;
  if (tri_polygon) check_tri_polygon(*tri_polygon, mesh.input_face_count);
  TopologyReport report;
  const std::vector<int> boundary_sides = count_elements(s, report);
  std::vector<int> diagonals;
  if (tri_polygon) diagonals = count_polygons(s, *tri_polygon, report);
  collect_boundary_loops(s, report.components);
  classify_components(boundary_sides, tri_polygon ? &diagonals : nullptr, report);
  cross_check(mesh, report);
  return report;
}

}  // namespace genusmap
