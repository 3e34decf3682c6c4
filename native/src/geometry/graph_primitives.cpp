#include "genusmap/geometry/graph_primitives.h"

#include <utility>

namespace genusmap {

int find_edge(const SurfaceGraph& graph, int a, int b) {
  for (int k = graph.vertex_edge_start[a]; k < graph.vertex_edge_start[a + 1]; ++k) {
    const int e = graph.vertex_edges[k];
    if (graph.other_vertex(e, a) == b) return e;
  }
  return -1;
}

std::vector<std::vector<int>> boundary_loops(const SurfaceGraph& graph) {
  std::vector<int> next(static_cast<size_t>(graph.vertex_count), -1);
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (!graph.is_boundary(e)) continue;
    const auto [a, b] = graph.edge_vertices[e];
    if (graph.edge_faces[e][0] >= 0)
      next[a] = b;  // the face runs a -> b
    else
      next[b] = a;
  }
  std::vector<std::vector<int>> loops;
  std::vector<char> seen(static_cast<size_t>(graph.vertex_count), 0);
  for (int start = 0; start < graph.vertex_count; ++start) {
    if (next[start] < 0 || seen[start]) continue;
    std::vector<int> loop;
    for (int v = start; v >= 0 && !seen[v]; v = next[v]) {
      seen[v] = 1;
      loop.push_back(v);
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

int face_components(const SurfaceGraph& graph, std::vector<int>& component) {
  component.assign(static_cast<size_t>(graph.face_count), -1);
  int count = 0;
  std::vector<int> queue;
  for (int seed = 0; seed < graph.face_count; ++seed) {
    if (component[seed] >= 0) continue;
    component[seed] = count;
    queue.assign(1, seed);
    while (!queue.empty()) {
      const int f = queue.back();
      queue.pop_back();
      for (int e : graph.face_edges[f]) {
        const int h = graph.other_face(e, f);
        if (h >= 0 && component[h] < 0) component[h] = count, queue.push_back(h);
      }
    }
    ++count;
  }
  return count;
}

int face_components(const SurfaceGraph& graph) {
  std::vector<int> component;
  return face_components(graph, component);
}

std::vector<char> boundary_vertices(const SurfaceGraph& graph) {
  std::vector<char> on_boundary(static_cast<size_t>(graph.vertex_count), 0);
  for (int e = 0; e < graph.edge_count(); ++e)
    if (graph.is_boundary(e)) on_boundary[graph.edge_vertices[e][0]] = on_boundary[graph.edge_vertices[e][1]] = 1;
  return on_boundary;
}

}  // namespace genusmap
