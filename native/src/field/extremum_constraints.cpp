#include "genusmap/field/extremum_constraints.h"

#include <algorithm>

#include "genusmap/geometry/shortest_paths.h"

namespace genusmap {

ExtremumConstraints protrusion_extrema(const SurfaceGraph& graph, int source, double tip_radius) {
  ExtremumConstraints c;
  c.minimum = source;
  const ShortestPaths from_source = shortest_paths(graph, {source});
  const std::vector<double>& d = from_source.distance;
  double largest = 0.0;
  for (double x : d)
    if (x < kBlocked) largest = std::max(largest, x);
  const double radius = tip_radius * largest;
  // candidates: local maxima of the distance over their one-ring, far enough from the source, in decreasing order;
  // each accepted tip suppresses the candidates within `radius` of it
  std::vector<int> candidates;
  for (int v = 0; v < graph.vertex_count; ++v) {
    if (!(d[v] < kBlocked) || d[v] < 2.0 * radius) continue;
    bool local_max = true;
    for (int k = graph.vertex_edge_start[v]; k < graph.vertex_edge_start[v + 1] && local_max; ++k)
      local_max = d[graph.other_vertex(graph.vertex_edges[k], v)] <= d[v];
    if (local_max) candidates.push_back(v);
  }
  std::sort(candidates.begin(), candidates.end(), [&](int a, int b) { return d[a] > d[b]; });
  std::vector<char> suppressed(static_cast<size_t>(graph.vertex_count), 0);
  for (int v : candidates) {
    if (suppressed[v]) continue;
    c.maxima.push_back(v);
    if (c.maxima.size() >= 32) break;  // enough protrusions for any model; keeps the cost bounded
    const ShortestPaths around = shortest_paths(graph, {v});
    for (int w = 0; w < graph.vertex_count; ++w)
      if (around.distance[w] <= radius) suppressed[w] = 1;
  }
  if (c.maxima.empty())
    c.maxima.push_back(static_cast<int>(
        std::max_element(d.begin(), d.end(),
                         [](double x, double y) { return (x < kBlocked ? x : -1.0) < (y < kBlocked ? y : -1.0); }) -
        d.begin()));
  return c;
}

}  // namespace genusmap
