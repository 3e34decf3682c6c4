#include "genusmap/cut/min_cut_smoothing.h"

#include <Eigen/Geometry>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <limits>
#include <map>

#include "genusmap/cut/handle_loops.h"

namespace genusmap {
namespace {

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using FlowGraph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<
        boost::vertex_index_t, long,
        boost::property<boost::vertex_color_t, boost::default_color_type,
                        boost::property<boost::vertex_distance_t, long,
                                        boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>>,
    boost::property<boost::edge_capacity_t, double,
                    boost::property<boost::edge_residual_capacity_t, double,
                                    boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;

void add_arc_pair(FlowGraph& g, long u, long v, double capacity) {
  auto capacity_map = boost::get(boost::edge_capacity, g);
  auto reverse = boost::get(boost::edge_reverse, g);
  const auto e = boost::add_edge(u, v, g).first;
  const auto r = boost::add_edge(v, u, g).first;
  capacity_map[e] = capacity;
  capacity_map[r] = capacity;
  reverse[e] = r;
  reverse[r] = e;
}

// faces within `rings` vertex rings of the loop
std::vector<char> strip_faces(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3i>& F,
                              const std::vector<int>& loop, int rings) {
  std::vector<int> depth(static_cast<size_t>(graph.vertex_count), -1);
  std::vector<int> queue;
  for (int v : loop) {
    depth[v] = 0;
    queue.push_back(v);
  }
  for (size_t q = 0; q < queue.size(); ++q) {
    const int v = queue[q];
    if (depth[v] >= rings) continue;
    for (int k = graph.vertex_edge_start[v]; k < graph.vertex_edge_start[v + 1]; ++k) {
      const int w = graph.other_vertex(graph.vertex_edges[k], v);
      if (depth[w] < 0) {
        depth[w] = depth[v] + 1;
        queue.push_back(w);
      }
    }
  }
  std::vector<char> in_strip(static_cast<size_t>(graph.face_count), 0);
  for (int f = 0; f < graph.face_count; ++f)
    in_strip[f] = depth[F(f, 0)] >= 0 && depth[F(f, 1)] >= 0 && depth[F(f, 2)] >= 0;
  return in_strip;
}

// Left / right sides of the loop inside the strip: the faces that run each loop edge forward (+1) / backward (-1),
// flooded inside the strip without crossing the loop. Empty when the strip is not two-sided (a flood meets the other
// side).
std::vector<signed char> strip_sides(const SurfaceGraph& graph, const std::vector<char>& in_strip,
                                     const std::vector<int>& loop, const std::vector<int>& loop_edges,
                                     const std::vector<char>& on_loop) {
  std::vector<signed char> side(static_cast<size_t>(graph.face_count), 0);
  std::vector<int> queue;
  for (size_t i = 0; i < loop.size(); ++i) {
    const int e = loop_edges[i];
    const bool forward = graph.edge_vertices[e][0] == loop[i];  // the loop runs a->b on this edge
    const int left = graph.edge_faces[e][forward ? 0 : 1], right = graph.edge_faces[e][forward ? 1 : 0];
    for (auto [f, s] : {std::pair<int, signed char>{left, 1}, {right, -1}}) {
      if (f < 0 || !in_strip[f]) continue;
      if (side[f] == -s) return {};
      if (side[f] == 0) {
        side[f] = s;
        queue.push_back(f);
      }
    }
  }
  for (size_t q = 0; q < queue.size(); ++q) {
    const int f = queue[q];
    for (int e : graph.face_edges[f]) {
      if (on_loop[e]) continue;
      const int g = graph.other_face(e, f);
      if (g < 0 || !in_strip[g]) continue;
      if (side[g] == 0) {
        side[g] = side[f];
        queue.push_back(g);
      } else if (side[g] != side[f]) {
        return {};
      }
    }
  }
  return side;
}

// The source side of the minimum cut of the strip's dual graph (a node per sided face, `node` numbering them; the
// source joined to the left side's outer faces, the sink to the right side's): per node, 1 if on the source side.
// Empty when one side has no outer face.
std::vector<char> min_cut_source_side(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3d>& V,
                                      const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<signed char>& side,
                                      const std::vector<long>& node, long count, const std::vector<char>& blocked,
                                      double mean_length, const SmoothingOptions& options) {
  const long source = count, sink = count + 1;
  FlowGraph g(static_cast<size_t>(count + 2));
  const double infinite = 1e30;
  bool has_source = false, has_sink = false;
  auto normal = [&](int f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a));
  };
  for (int e = 0; e < graph.edge_count(); ++e) {
    const int f0 = graph.edge_faces[e][0], f1 = graph.edge_faces[e][1];
    const bool in0 = f0 >= 0 && node[f0] >= 0, in1 = f1 >= 0 && node[f1] >= 0;
    if (in0 && in1) {
      const Eigen::Vector3d n0 = normal(f0), n1 = normal(f1);
      const double denom = n0.norm() * n1.norm();
      const double cosine = denom > 0 ? n0.dot(n1) / denom : 1.0;
      const double c =
          blocked[e] ? infinite : options.dihedral_weight * 0.5 * (1.0 + cosine) + graph.edge_length[e] / mean_length;
      add_arc_pair(g, node[f0], node[f1], c);
    } else if (in0 != in1) {
      // an outer edge of the strip: its face is a terminal of its side
      const int f = in0 ? f0 : f1;
      if (side[f] > 0) {
        add_arc_pair(g, source, node[f], infinite);
        has_source = true;
      } else {
        add_arc_pair(g, node[f], sink, infinite);
        has_sink = true;
      }
    }
  }
  if (!has_source || !has_sink) return {};
  boost::boykov_kolmogorov_max_flow(g, source, sink);
  // reachable from the source through unsaturated arcs
  auto residual = boost::get(boost::edge_residual_capacity, g);
  std::vector<char> reach(static_cast<size_t>(count + 2), 0);
  std::vector<long> stack{source};
  reach[source] = 1;
  while (!stack.empty()) {
    const long u = stack.back();
    stack.pop_back();
    for (auto [it, end] = boost::out_edges(u, g); it != end; ++it) {
      const long v = static_cast<long>(boost::target(*it, g));
      if (!reach[v] && residual[*it] > 1e-12) {
        reach[v] = 1;
        stack.push_back(v);
      }
    }
  }
  return reach;
}

// The cut edges between the two sides, oriented with the source side on their left, as one simple cycle; empty if
// they do not form one.
std::vector<int> cut_cycle(const SurfaceGraph& graph, const std::vector<long>& node, const std::vector<char>& reach) {
  std::map<int, int> next;
  for (int e = 0; e < graph.edge_count(); ++e) {
    const int f0 = graph.edge_faces[e][0], f1 = graph.edge_faces[e][1];
    if (f0 < 0 || f1 < 0 || node[f0] < 0 || node[f1] < 0) continue;
    if (reach[node[f0]] == reach[node[f1]]) continue;
    // face 0 runs a->b; with face 0 on the source side the cycle runs a->b
    int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    if (!reach[node[f0]]) std::swap(a, b);
    if (next.count(a)) return {};
    next[a] = b;
  }
  if (next.size() < 3) return {};
  std::vector<int> cycle{next.begin()->first};
  while (true) {
    auto it = next.find(cycle.back());
    if (it == next.end()) return {};
    if (it->second == cycle.front()) break;
    cycle.push_back(it->second);
    if (cycle.size() > next.size()) return {};
  }
  if (cycle.size() != next.size()) return {};
  return cycle;
}

}  // namespace

std::vector<int> min_cut_smoothing(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3d>& V,
                                   const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& loop,
                                   const std::vector<char>& blocked, const SmoothingOptions& options) {
  const std::vector<int> loop_edges = cycle_edges(graph, loop);
  std::vector<char> on_loop(static_cast<size_t>(graph.edge_count()), 0);
  for (int e : loop_edges) on_loop[e] = 1;
  double mean_length = 0.0;
  for (double l : graph.edge_length) mean_length += l;
  mean_length = std::max(mean_length / std::max(graph.edge_count(), 1), 1e-300);

  for (int rings = options.rings; rings >= 1; rings /= 2) {
    const std::vector<char> in_strip = strip_faces(graph, F, loop, rings);
    const std::vector<signed char> side = strip_sides(graph, in_strip, loop, loop_edges, on_loop);
    if (side.empty()) continue;
    // dual graph of the strip: node per strip face, plus source (left outer side) and sink (right outer side)
    std::vector<long> node(static_cast<size_t>(graph.face_count), -1);
    long count = 0;
    for (int f = 0; f < graph.face_count; ++f)
      if (in_strip[f] && side[f] != 0) node[f] = count++;
    const std::vector<char> reach = min_cut_source_side(graph, V, F, side, node, count, blocked, mean_length, options);
    if (reach.empty()) continue;
    std::vector<int> cycle = cut_cycle(graph, node, reach);
    if (!cycle.empty()) return cycle;
  }
  return loop;
}

}  // namespace genusmap
