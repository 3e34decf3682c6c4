#include "genusmap/cut/boundary_linking.h"

#include <algorithm>

#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/geometry/shortest_paths.h"

namespace genusmap {

bool link_boundaries_geodesic(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                              const SurfaceGraph& graph, std::vector<char>& seam, const std::vector<double>& weights) {
  const CutMesh cut = cut_open(V, F, graph, seam, false);
  const SurfaceGraph cut_graph = build_surface_graph(cut.positions, cut.faces);
  if (face_components(cut_graph) != 1) return false;
  const std::vector<std::vector<int>> loops = boundary_loops(cut_graph);
  if (loops.size() <= 1) return true;
  // the cut mesh's edges carry the weights of the edges they copy
  std::vector<double> cut_weights(static_cast<size_t>(cut_graph.edge_count()));
  for (int e = 0; e < cut_graph.edge_count(); ++e) {
    const int a = cut.vertex_origin[cut_graph.edge_vertices[e][0]],
              b = cut.vertex_origin[cut_graph.edge_vertices[e][1]];
    const int original = find_edge(graph, a, b);
    cut_weights[e] = original >= 0 ? weights[original] : kBlocked;
  }
  std::vector<int> loop_of(static_cast<size_t>(cut_graph.vertex_count), -1);
  for (size_t l = 0; l < loops.size(); ++l)
    for (int v : loops[l]) loop_of[v] = static_cast<int>(l);
  const size_t longest = longest_loop(cut.positions, loops);  // start from the outer boundary
  std::vector<char> merged(loops.size(), 0);
  merged[longest] = 1;
  // Each step joins the nearest loop not yet joined to everything joined so far (the loops and the paths between
  // them): its loop and path become sources too, and the distances only drop near them, so one search grows over
  // every step (GrowingShortestPaths) instead of a search of the whole surface per loop.
  GrowingShortestPaths search(cut_graph, cut_weights);
  search.add_sources(loops[longest]);
  const ShortestPaths& sp = search.paths();
  for (size_t step = 1; step < loops.size(); ++step) {
    int target = -1;
    for (size_t l = 0; l < loops.size(); ++l)
      if (!merged[l])
        for (int v : loops[l])
          if (sp.distance[v] < kBlocked && (target < 0 || sp.distance[v] < sp.distance[target] ||
                                            (sp.distance[v] == sp.distance[target] && v < target)))
            target = v;
    if (target < 0) return false;
    const std::vector<int> path = sp.path_to_source(target);
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const int e = find_edge(graph, cut.vertex_origin[path[i]], cut.vertex_origin[path[i + 1]]);
      if (e >= 0 && !graph.is_boundary(e)) seam[e] = 1;
    }
    merged[loop_of[target]] = 1;
    std::vector<int> sources = loops[loop_of[target]];
    sources.insert(sources.end(), path.begin(), path.end());
    search.add_sources(sources);
  }
  return true;
}

size_t longest_loop(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<std::vector<int>>& loops) {
  // Loops of equal length (the two sides of one cut loop, mirror images on a symmetric mesh) differ only by the
  // rounding of their sums: a loop must be longer by more than that to win, so the first of equal loops is taken
  // whatever the input's scale or offset.
  constexpr double kEqual = 1e-9;  // relative
  size_t longest = 0;
  double longest_length = -1.0;
  for (size_t l = 0; l < loops.size(); ++l) {
    const double length = cycle_length(V, loops[l]);
    if (length > longest_length * (1.0 + kEqual)) {
      longest_length = length;
      longest = l;
    }
  }
  return longest;
}

int prune_dangling_seams(const SurfaceGraph& graph, std::vector<char>& seam) {
  std::vector<int> degree(static_cast<size_t>(graph.vertex_count), 0);
  const std::vector<char> on_boundary = boundary_vertices(graph);
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (seam[e])
      for (int v : graph.edge_vertices[e]) ++degree[v];
  }
  std::vector<int> stack;
  for (int v = 0; v < graph.vertex_count; ++v)
    if (degree[v] == 1 && !on_boundary[v]) stack.push_back(v);
  int removed = 0;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (degree[v] != 1 || on_boundary[v]) continue;
    for (int k = graph.vertex_edge_start[v]; k < graph.vertex_edge_start[v + 1]; ++k) {
      const int e = graph.vertex_edges[k];
      if (!seam[e]) continue;
      seam[e] = 0;
      ++removed;
      --degree[v];
      const int w = graph.other_vertex(e, v);
      if (--degree[w] == 1 && !on_boundary[w]) stack.push_back(w);
      break;
    }
  }
  return removed;
}

}  // namespace genusmap
