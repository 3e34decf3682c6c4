#include "genusmap/geometry/shortest_paths.h"

#include <algorithm>
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/detail/d_ary_heap.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#include <boost/property_map/function_property_map.hpp>
#include <cstddef>
#include <iterator>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace genusmap {
namespace {

struct Arc {
  int edge;
};
// int vertices and arc indices: half the memory of the default size_t ones, which fresh pages make count.
using CsrGraph =
    boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, Arc, boost::no_property, int, int>;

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
// grouped by vertex: the arcs come sorted by source, so Boost builds the CSR graph without sorting. They are read
// straight from those lists (no arc arrays in between); the same walk gives each arc's edge.
class ArcWalk {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = std::pair<int, int>;
  using difference_type = std::ptrdiff_t;
  using pointer = const value_type*;
  using reference = const value_type&;
  ArcWalk(const SurfaceGraph& graph, const std::vector<double>& w, bool end)
      : g_(&graph), w_(&w), j_(end ? static_cast<int>(graph.vertex_edges.size()) : 0) {
    settle();
  }
  bool operator!=(const ArcWalk& o) const { return j_ != o.j_; }
  bool operator==(const ArcWalk& o) const { return j_ == o.j_; }
  ArcWalk& operator++() {
    ++j_;
    settle();
    return *this;
  }
  const std::pair<int, int>* operator->() const { return &arc_; }
  const std::pair<int, int>& operator*() const { return arc_; }
  int edge() const { return g_->vertex_edges[j_]; }

 private:
  void settle() {  // to the next unblocked arc, and its source vertex
    const int size = static_cast<int>(g_->vertex_edges.size());
    while (j_ < size && !((*w_)[g_->vertex_edges[j_]] < kBlocked)) ++j_;
    if (j_ >= size) return;
    while (g_->vertex_edge_start[a_ + 1] <= j_) ++a_;
    const auto [p, q] = g_->edge_vertices[g_->vertex_edges[j_]];
    arc_ = {a_, p == a_ ? q : p};
  }
  const SurfaceGraph* g_;
  const std::vector<double>* w_;
  int j_ = 0, a_ = 0;
  std::pair<int, int> arc_{0, 0};
};

// The arcs' edge properties, walked in step with the arcs.
class ArcEdges {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = Arc;
  using difference_type = std::ptrdiff_t;
  using pointer = const Arc*;
  using reference = Arc;
  explicit ArcEdges(ArcWalk walk) : walk_(walk) {}
  Arc operator*() const { return {walk_.edge()}; }
  ArcEdges& operator++() {
    ++walk_;
    return *this;
  }
  ArcEdges operator++(int) {
    ArcEdges before = *this;
    ++walk_;
    return before;
  }

 private:
  ArcWalk walk_;
};

CsrGraph edge_graph(const SurfaceGraph& graph, const std::vector<double>& w) {
  int arcs = 0;
  for (int e = 0; e < graph.edge_count(); ++e)
    if (w[e] < kBlocked) arcs += 2;
  const ArcWalk begin(graph, w, false), end(graph, w, true);
  return CsrGraph(boost::edges_are_sorted, begin, end, ArcEdges(begin), graph.vertex_count, arcs);
}

}  // namespace

struct GrowingShortestPaths::Impl {
  std::vector<double> weights;
  std::vector<char> in_graph;  // per edge: its arcs are in `graph` (a finite weight at construction)
  CsrGraph graph;
  ShortestPaths paths;
  std::vector<int> unfinished;  // still queued when a search stopped at its targets: the next search resumes them
  std::vector<int> reached;     // every vertex a search gave a distance, for clear()
  std::vector<std::size_t> heap_index;  // per vertex: its place in the search's queue (size_t(-1): not queued)
};

GrowingShortestPaths::GrowingShortestPaths(const SurfaceGraph& graph, const std::vector<double>& weights)
    : impl_(std::make_unique<Impl>()) {
  impl_->weights = weights.empty() ? graph.edge_length : weights;
  if (impl_->weights.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("weights needs one value per edge");
  impl_->graph = edge_graph(graph, impl_->weights);
  impl_->in_graph.resize(impl_->weights.size());
  for (size_t e = 0; e < impl_->weights.size(); ++e) impl_->in_graph[e] = impl_->weights[e] < kBlocked;
  impl_->paths.distance.assign(static_cast<size_t>(graph.vertex_count), kBlocked);
  impl_->paths.predecessor.resize(static_cast<size_t>(graph.vertex_count));
  for (int v = 0; v < graph.vertex_count; ++v) impl_->paths.predecessor[v] = v;
  impl_->heap_index.assign(static_cast<size_t>(graph.vertex_count), static_cast<std::size_t>(-1));
}

GrowingShortestPaths::~GrowingShortestPaths() = default;

const ShortestPaths& GrowingShortestPaths::paths() const { return impl_->paths; }

ShortestPaths GrowingShortestPaths::release() { return std::move(impl_->paths); }

// Dijkstra's search over the CSR graph, its per-vertex state kept from one search to the next. Later sources
// are a decrease-only update of the distances so far: a vertex is queued only when its distance drops, so each new
// source takes only the vertices it brings nearer (Boost's no-init Dijkstra would queue every white neighbour of a
// vertex it takes, improved or not). A first search costs in proportion to the vertices it reaches too, not to the
// surface (Boost's sets up colours and heap positions for every vertex): the handle loops' thousands of short
// searches between two nearby vertices take a few dozen vertices each. One search serves both, so a search that stops
// at its targets gives exactly the paths (ties included) of one that does not.
void GrowingShortestPaths::add_sources(const std::vector<int>& sources, const std::vector<int>& targets) {
  Impl& s = *impl_;
  for (int t : targets)
    if (t < 0 || t >= static_cast<int>(s.paths.distance.size())) throw std::out_of_range("target vertex out of range");
  for (int v : sources)
    if (v < 0 || v >= static_cast<int>(s.paths.distance.size())) throw std::out_of_range("source vertex out of range");
  search(s, sources, targets);
}

void GrowingShortestPaths::search(Impl& s, const std::vector<int>& sources, const std::vector<int>& targets) {
  const CsrGraph& g = s.graph;
  std::vector<double>& distance = s.paths.distance;
  // Boost's 4-ary heap with decrease-key (the one its Dijkstra uses), its per-vertex places kept from one search to
  // the next: every vertex popped, or left queued and popped into `unfinished` below, is back at "not queued".
  using Places = boost::iterator_property_map<std::size_t*, boost::identity_property_map>;
  using Keys = boost::iterator_property_map<double*, boost::identity_property_map>;
  boost::d_ary_heap_indirect<int, 4, Places, Keys, std::less<double>> queue(Keys(distance.data()),
                                                                            Places(s.heap_index.data()));
  for (int v : sources) {
    if (distance[v] == 0.0 && s.paths.predecessor[v] == v) continue;  // already a source (or listed twice)
    if (!(distance[v] < kBlocked)) s.reached.push_back(v);
    distance[v] = 0.0;
    s.paths.predecessor[v] = v;
    queue.push_or_update(v);
  }
  // what an earlier search left queued when it stopped at its targets resumes here
  for (int v : s.unfinished) queue.push_or_update(v);
  s.unfinished.clear();
  auto targets_final = [&](double reached) {
    for (int t : targets)
      if (distance[t] > reached) return false;
    return true;
  };
  while (!queue.empty()) {
    const int u = queue.top();
    const double d = distance[u];
    if (!targets.empty() && targets_final(d)) break;
    queue.pop();
    const auto [first, last] = boost::out_edges(u, g);
    for (auto it = first; it != last; ++it) {
      const auto arc = *it;
      const int v = static_cast<int>(boost::target(arc, g));
      const double nearer = d + s.weights[g[arc].edge];
      if (!(nearer < distance[v])) continue;
      if (!(distance[v] < kBlocked)) s.reached.push_back(v);
      distance[v] = nearer;
      s.paths.predecessor[v] = u;
      queue.push_or_update(v);
    }
  }
  // Every target is final (or everything is); the vertices still queued keep upper bounds and resume next time.
  while (!queue.empty()) {
    s.unfinished.push_back(queue.top());
    queue.pop();
  }
}

void GrowingShortestPaths::set_weight(int edge, double weight) {
  Impl& s = *impl_;
  if (edge < 0 || edge >= static_cast<int>(s.weights.size())) throw std::out_of_range("edge out of range");
  if (weight < kBlocked && !s.in_graph[edge])
    throw std::invalid_argument("only an edge with a finite weight at construction can have one again");
  s.weights[edge] = weight;
}

void GrowingShortestPaths::clear() {
  Impl& s = *impl_;
  for (int v : s.reached) {
    s.paths.distance[v] = kBlocked;
    s.paths.predecessor[v] = v;
  }
  s.reached.clear();
  s.unfinished.clear();
}

ShortestPaths shortest_paths(const SurfaceGraph& graph, const std::vector<int>& sources,
                             const std::vector<double>& weights) {
  GrowingShortestPaths search(graph, weights);
  search.add_sources(sources);
  return search.release();
}

namespace {
struct Reached {};  // thrown to stop a search at its target

class StopAt : public boost::default_dijkstra_visitor {
 public:
  explicit StopAt(int target) : target_(target) {}
  template <class Vertex, class Graph>
  void examine_vertex(Vertex u, const Graph&) const {
    if (static_cast<int>(u) == target_) throw Reached{};
  }

 private:
  int target_;
};
}  // namespace

std::vector<int> shortest_path_within(const SurfaceGraph& graph, const std::vector<int>& region, int from, int to,
                                      const std::vector<double>& weights) {
  std::unordered_map<int, int> local;  // region vertex -> local id
  std::vector<int> global;             // local id -> vertex
  local.reserve(region.size());
  for (int v : region)
    if (local.emplace(v, static_cast<int>(global.size())).second) global.push_back(v);
  const auto a = local.find(from), b = local.find(to);
  if (a == local.end() || b == local.end()) return {};
  // Both directions of the region's unblocked edges, each edge taken once from its lower end in region order and
  // stably sorted by source: every vertex's arcs in the order an adjacency list built that way has them (the order
  // in which equally short paths are preferred).
  struct Added {
    int from, to, edge;
  };
  std::vector<Added> added;
  for (int lv = 0; lv < static_cast<int>(global.size()); ++lv) {
    const int v = global[lv];
    for (int k = graph.vertex_edge_start[v]; k < graph.vertex_edge_start[v + 1]; ++k) {
      const int e = graph.vertex_edges[k];
      const int w = graph.other_vertex(e, v);
      if (w < v || !(weights[e] < kBlocked)) continue;
      const auto it = local.find(w);
      if (it == local.end()) continue;
      added.push_back({lv, it->second, e});
      added.push_back({it->second, lv, e});
    }
  }
  std::stable_sort(added.begin(), added.end(), [](const Added& x, const Added& y) { return x.from < y.from; });
  std::vector<std::pair<int, int>> arcs;
  std::vector<Arc> arc_edges;
  arcs.reserve(added.size());
  arc_edges.reserve(added.size());
  for (const Added& a : added) {
    arcs.push_back({a.from, a.to});
    arc_edges.push_back({a.edge});
  }
  const int n = static_cast<int>(global.size());
  const CsrGraph g(boost::edges_are_sorted, arcs.begin(), arcs.end(), arc_edges.begin(), n);
  std::vector<int> predecessor(static_cast<size_t>(n));
  std::vector<double> distance(static_cast<size_t>(n), kBlocked);
  const auto index = boost::get(boost::vertex_index, g);
  const auto weight_map = boost::make_function_property_map<CsrGraph::edge_descriptor, double>(
      [&](const CsrGraph::edge_descriptor& d) { return weights[g[d].edge]; });
  try {  // from `to`, until `from` is final
    boost::dijkstra_shortest_paths(g, b->second,
                                   boost::predecessor_map(boost::make_iterator_property_map(predecessor.begin(), index))
                                       .distance_map(boost::make_iterator_property_map(distance.begin(), index))
                                       .weight_map(weight_map)
                                       .distance_inf(kBlocked)
                                       .visitor(StopAt(a->second)));
  } catch (const Reached&) {
  }
  if (!(distance[a->second] < kBlocked)) return {};
  std::vector<int> path{a->second};
  while (path.back() != b->second) path.push_back(predecessor[path.back()]);
  for (int& v : path) v = global[v];
  return path;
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
