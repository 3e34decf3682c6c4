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

namespace {

// Both directions of every edge that is not blocked, in the order of the graph's own vertex-edge lists, which are
// grouped by vertex: the arcs come sorted by source, so Boost builds the CSR graph without sorting.
CsrGraph edge_graph(const SurfaceGraph& graph, const std::vector<double>& w) {
  std::vector<std::pair<int, int>> arcs;
  std::vector<Arc> arc_props;
  arcs.reserve(graph.vertex_edges.size());
  arc_props.reserve(graph.vertex_edges.size());
  for (int a = 0; a < graph.vertex_count; ++a)
    for (int j = graph.vertex_edge_start[a]; j < graph.vertex_edge_start[a + 1]; ++j) {
      const int e = graph.vertex_edges[j];
      if (!(w[e] < kBlocked)) continue;
      const auto [p, q] = graph.edge_vertices[e];
      arcs.push_back({a, p == a ? q : p});
      arc_props.push_back({e});
    }
  return CsrGraph(boost::edges_are_sorted, arcs.begin(), arcs.end(), arc_props.begin(),
                  static_cast<size_t>(graph.vertex_count));
}

}  // namespace

struct GrowingShortestPaths::Impl {
  std::vector<double> weights;
  CsrGraph graph;
  ShortestPaths paths;
  std::vector<boost::default_color_type> color;
};

GrowingShortestPaths::GrowingShortestPaths(const SurfaceGraph& graph, const std::vector<double>& weights)
    : impl_(std::make_unique<Impl>()) {
  impl_->weights = weights.empty() ? graph.edge_length : weights;
  if (impl_->weights.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("weights needs one value per edge");
  impl_->graph = edge_graph(graph, impl_->weights);
  impl_->paths.distance.assign(static_cast<size_t>(graph.vertex_count), kBlocked);
  impl_->paths.predecessor.resize(static_cast<size_t>(graph.vertex_count));
  for (int v = 0; v < graph.vertex_count; ++v) impl_->paths.predecessor[v] = v;
  impl_->color.resize(static_cast<size_t>(graph.vertex_count));
}

GrowingShortestPaths::~GrowingShortestPaths() = default;

const ShortestPaths& GrowingShortestPaths::paths() const { return impl_->paths; }

ShortestPaths GrowingShortestPaths::release() { return std::move(impl_->paths); }

void GrowingShortestPaths::add_sources(const std::vector<int>& sources) {
  Impl& s = *impl_;
  const CsrGraph& g = s.graph;
  std::vector<int> fresh;
  for (int v : sources) {
    if (v < 0 || v >= static_cast<int>(s.paths.distance.size())) throw std::out_of_range("source vertex out of range");
    if (s.paths.distance[v] == 0.0 && s.paths.predecessor[v] == v) continue;  // already a source
    s.paths.distance[v] = 0.0;
    s.paths.predecessor[v] = v;
    fresh.push_back(v);
  }
  if (fresh.empty()) return;
  // Boost's no-init Dijkstra keeps the current distances as upper bounds: only vertices the new sources bring closer
  // are relaxed again.
  std::fill(s.color.begin(), s.color.end(), boost::white_color);
  auto index = boost::get(boost::vertex_index, g);
  auto weight_map = boost::make_function_property_map<CsrGraph::edge_descriptor, double>(
      [&](const CsrGraph::edge_descriptor& d) { return s.weights[g[d].edge]; });
  boost::dijkstra_shortest_paths_no_init(
      g, fresh.begin(), fresh.end(), boost::make_iterator_property_map(s.paths.predecessor.begin(), index),
      boost::make_iterator_property_map(s.paths.distance.begin(), index), weight_map, index, std::less<double>(),
      boost::closed_plus<double>(kBlocked), 0.0, boost::default_dijkstra_visitor(),
      boost::make_iterator_property_map(s.color.begin(), index));
}

ShortestPaths shortest_paths(const SurfaceGraph& graph, const std::vector<int>& sources,
                             const std::vector<double>& weights) {
  GrowingShortestPaths search(graph, weights);
  search.add_sources(sources);
  return search.release();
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
