#include "genusmap/geometry/shortest_paths.h"

#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <stdexcept>
#include <utility>

namespace genusmap {
namespace {

struct Arc {
  int edge;
};
using CsrGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, Arc>;

}  // namespace

std::vector<int> ShortestPaths::path_to_source(int v) const {
  std::vector<int> path{v};
  while (predecessor[v] != v) {
    v = predecessor[v];
    path.push_back(v);
    if (path.size() > predecessor.size()) throw std::logic_error("internal error: predecessor cycle");
  }
  return path;
}

ShortestPaths shortest_paths(const SurfaceGraph& graph, const std::vector<int>& sources,
                             const std::vector<double>& weights) {
  std::vector<std::pair<int, int>> arcs;
  std::vector<Arc> arc_props;
  arcs.reserve(2 * static_cast<size_t>(graph.edge_count()));
  arc_props.reserve(arcs.capacity());
  const std::vector<double>& w = weights.empty() ? graph.edge_length : weights;
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (!(w[e] < kBlocked)) continue;
    const auto [a, b] = graph.edge_vertices[e];
    arcs.push_back({a, b});
    arc_props.push_back({e});
    arcs.push_back({b, a});
    arc_props.push_back({e});
  }
  CsrGraph g(boost::edges_are_unsorted_multi_pass, arcs.begin(), arcs.end(), arc_props.begin(),
             static_cast<size_t>(graph.vertex_count));
  auto weight_map = boost::make_function_property_map<CsrGraph::edge_descriptor, double>(
      [&](const CsrGraph::edge_descriptor& d) { return w[g[d].edge]; });

  ShortestPaths result;
  result.distance.assign(static_cast<size_t>(graph.vertex_count), kBlocked);
  result.predecessor.resize(static_cast<size_t>(graph.vertex_count));
  for (int v = 0; v < graph.vertex_count; ++v) result.predecessor[v] = v;
  if (sources.empty()) return result;
  auto index = boost::get(boost::vertex_index, g);
  boost::dijkstra_shortest_paths(
      g, sources.begin(), sources.end(),
      boost::make_iterator_property_map(result.predecessor.begin(), index),
      boost::make_iterator_property_map(result.distance.begin(), index), weight_map, index, std::less<double>(),
      boost::closed_plus<double>(kBlocked), kBlocked, 0.0, boost::default_dijkstra_visitor());
  return result;
}

std::array<int, 2> farthest_pair(const SurfaceGraph& graph, int start) {
  auto farthest = [&](int from) {
    const ShortestPaths sp = shortest_paths(graph, {from});
    int best = from;
    for (int v = 0; v < graph.vertex_count; ++v)
      if (sp.distance[v] < kBlocked && sp.distance[v] > sp.distance[best]) best = v;
    return best;
  };
  const int a = farthest(start);
  return {a, farthest(a)};
}

}  // namespace genusmap
