#include "genusmap/geometry/surface_graph.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace genusmap {

SurfaceGraph build_surface_graph(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  SurfaceGraph g;
  g.vertex_count = static_cast<int>(V.rows());
  g.face_count = static_cast<int>(F.rows());
  const int sides = 3 * g.face_count;
  // face sides bucketed by their smaller vertex (counting sort), each bucket sorted by the larger one
  std::vector<int> start(static_cast<size_t>(g.vertex_count) + 1, 0);
  auto low = [&](int side) { return std::min(F(side / 3, side % 3), F(side / 3, (side % 3 + 1) % 3)); };
  auto high = [&](int side) { return std::max(F(side / 3, side % 3), F(side / 3, (side % 3 + 1) % 3)); };
  for (int side = 0; side < sides; ++side) ++start[low(side) + 1];
  for (int v = 0; v < g.vertex_count; ++v) start[v + 1] += start[v];
  std::vector<std::pair<int, int>> keyed(static_cast<size_t>(sides));  // (larger vertex, side)
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int side = 0; side < sides; ++side) keyed[fill[low(side)]++] = {high(side), side};
  }
  g.face_edges.assign(static_cast<size_t>(g.face_count), {-1, -1, -1});
  // a closed surface has sides / 2 edges, a surface with boundary a few more
  g.edge_vertices.reserve(static_cast<size_t>(sides) / 2 + static_cast<size_t>(g.vertex_count) / 8 + 16);
  g.edge_faces.reserve(g.edge_vertices.capacity());
  g.edge_length.reserve(g.edge_vertices.capacity());
  for (int a = 0; a < g.vertex_count; ++a) {
    auto first = keyed.begin() + start[a], last = keyed.begin() + start[a + 1];
    std::sort(first, last);
    for (auto lo = first; lo != last;) {
      auto hi = lo + 1;
      while (hi != last && hi->first == lo->first) ++hi;
      if (hi - lo > 2) throw std::invalid_argument("edge shared by more than two faces: the surface is not manifold");
      const int e = g.edge_count(), b = lo->first;
      g.edge_vertices.push_back({a, b});
      std::array<int, 2> faces{-1, -1};
      for (auto k = lo; k != hi; ++k) {
        const int side = k->second, f = side / 3, i = side % 3;
        const int slot = F(f, i) == a ? 0 : 1;  // runs a->b: slot 0
        if (faces[slot] >= 0)
          throw std::invalid_argument("two faces run an edge the same way: orientation is inconsistent");
        faces[slot] = f;
        g.face_edges[f][i] = e;
      }
      g.edge_faces.push_back(faces);
      g.edge_length.push_back((V.row(a) - V.row(b)).norm());
      lo = hi;
    }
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
