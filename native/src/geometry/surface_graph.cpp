#include "genusmap/geometry/surface_graph.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <utility>

namespace genusmap {

SurfaceGraph build_surface_graph(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  SurfaceGraph g;
  g.vertex_count = static_cast<int>(V.rows());
  g.face_count = static_cast<int>(F.rows());
  const int sides = 3 * g.face_count;
  std::vector<std::pair<std::uint64_t, int>> keyed(static_cast<size_t>(sides));
  for (int f = 0; f < g.face_count; ++f)
    for (int i = 0; i < 3; ++i) {
      const auto a = static_cast<std::uint32_t>(F(f, i)), b = static_cast<std::uint32_t>(F(f, (i + 1) % 3));
      keyed[3 * f + i] = {(static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b), 3 * f + i};
    }
  std::sort(keyed.begin(), keyed.end());
  g.face_edges.assign(static_cast<size_t>(g.face_count), {-1, -1, -1});
  for (size_t lo = 0; lo < keyed.size();) {
    size_t hi = lo + 1;
    while (hi < keyed.size() && keyed[hi].first == keyed[lo].first) ++hi;
    if (hi - lo > 2) throw std::invalid_argument("edge shared by more than two faces: the surface is not manifold");
    const int e = g.edge_count();
    const int a = static_cast<int>(keyed[lo].first >> 32), b = static_cast<int>(keyed[lo].first & 0xffffffffu);
    g.edge_vertices.push_back({a, b});
    std::array<int, 2> faces{-1, -1};
    for (size_t k = lo; k < hi; ++k) {
      const int side = keyed[k].second, f = side / 3, i = side % 3;
      const int slot = F(f, i) == a ? 0 : 1;  // runs a->b: slot 0
      if (faces[slot] >= 0) throw std::invalid_argument("two faces run an edge the same way: orientation is inconsistent");
      faces[slot] = f;
      g.face_edges[f][i] = e;
    }
    g.edge_faces.push_back(faces);
    g.edge_length.push_back((V.row(a) - V.row(b)).norm());
    lo = hi;
  }
  g.vertex_edge_start.assign(static_cast<size_t>(g.vertex_count) + 1, 0);
  for (const auto& ab : g.edge_vertices) {
    ++g.vertex_edge_start[ab[0] + 1];
    ++g.vertex_edge_start[ab[1] + 1];
  }
  for (int v = 0; v < g.vertex_count; ++v) g.vertex_edge_start[v + 1] += g.vertex_edge_start[v];
  g.vertex_edges.resize(static_cast<size_t>(g.vertex_edge_start.back()));
  std::vector<int> fill(g.vertex_edge_start.begin(), g.vertex_edge_start.end() - 1);
  for (int e = 0; e < g.edge_count(); ++e) {
    g.vertex_edges[fill[g.edge_vertices[e][0]]++] = e;
    g.vertex_edges[fill[g.edge_vertices[e][1]]++] = e;
  }
  return g;
}

}  // namespace genusmap
