#include "genusmap/cut/handle_loops.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace genusmap {

std::vector<int> cycle_edges(const SurfaceGraph& graph, const std::vector<int>& cycle) {
  std::vector<int> edges;
  edges.reserve(cycle.size());
  for (size_t i = 0; i < cycle.size(); ++i) {
    const int e = find_edge(graph, cycle[i], cycle[(i + 1) % cycle.size()]);
    if (e < 0) throw std::logic_error("internal error: a loop steps between vertices that share no edge");
    edges.push_back(e);
  }
  return edges;
}

std::vector<std::vector<int>> simple_cycles(const std::vector<int>& closed_walk) {
  std::vector<std::vector<int>> cycles;
  std::vector<int> stack;
  std::unordered_map<int, size_t> position;
  auto push = [&](int v) {
    auto it = position.find(v);
    if (it == position.end()) {
      position[v] = stack.size();
      stack.push_back(v);
      return;
    }
    // v closes the cycle stack[it->second ...]; keep it if it has at least three vertices
    std::vector<int> cycle(stack.begin() + static_cast<std::ptrdiff_t>(it->second), stack.end());
    for (size_t k = it->second + 1; k < stack.size(); ++k) position.erase(stack[k]);
    stack.resize(it->second + 1);
    if (cycle.size() >= 3) cycles.push_back(std::move(cycle));
  };
  for (int v : closed_walk) push(v);
  if (!closed_walk.empty()) push(closed_walk.front());
  std::sort(cycles.begin(), cycles.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return cycles;
}

std::vector<int> route_on_allowed_edges(const SurfaceGraph& graph, const std::vector<int>& closed_walk,
                                        const std::vector<double>& weights) {
  std::vector<int> out;
  for (size_t i = 0; i < closed_walk.size(); ++i) {
    const int a = closed_walk[i], b = closed_walk[(i + 1) % closed_walk.size()];
    out.push_back(a);
    if (a == b) {
      out.pop_back();
      continue;
    }
    const int e = find_edge(graph, a, b);
    if (e >= 0 && weights[e] < kBlocked) continue;
    const ShortestPaths sp = shortest_paths(graph, {b}, weights);
    if (!(sp.distance[a] < kBlocked)) return {};
    std::vector<int> path = sp.path_to_source(a);  // a ... b
    out.insert(out.end(), path.begin() + 1, path.end() - 1);
  }
  return out;
}

bool keeps_connected(const SurfaceGraph& graph, const std::vector<char>& seam, const std::vector<int>& cycle) {
  std::vector<char> cut = seam;
  for (int e : cycle_edges(graph, cycle)) cut[e] = 1;
  std::vector<char> seen(static_cast<size_t>(graph.face_count), 0);
  std::vector<int> queue{0};
  seen[0] = 1;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int f = queue[q];
    for (int e : graph.face_edges[f]) {
      if (cut[e]) continue;
      const int g = graph.other_face(e, f);
      if (g >= 0 && !seen[g]) {
        seen[g] = 1;
        queue.push_back(g);
      }
    }
  }
  return static_cast<int>(queue.size()) == graph.face_count;
}

namespace {

// Shortest path from `from` to `to` (from first, to last) using only edges between vertices marked in `region`;
// through the whole surface if the region does not connect them. Empty if unreachable.
std::vector<int> path_within(const SurfaceGraph& graph, const std::vector<char>& region, int from, int to,
                             const std::vector<double>& weights) {
  if (from == to) return {from};
  std::vector<double> restricted = weights;
  for (int e = 0; e < graph.edge_count(); ++e)
    if (!region[graph.edge_vertices[e][0]] || !region[graph.edge_vertices[e][1]]) restricted[e] = kBlocked;
  ShortestPaths sp = shortest_paths(graph, {to}, restricted);
  if (!(sp.distance[from] < kBlocked)) sp = shortest_paths(graph, {to}, weights);
  if (!(sp.distance[from] < kBlocked)) return {};
  return sp.path_to_source(from);
}

}  // namespace

std::vector<int> lee_loop_walk(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3d>& V,
                               const ReebGraph& reeb, const ReebCycle& cycle, const std::vector<double>& weights) {
  // the handle's centroid: mean of the vertices on the cycle's contours
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  size_t count = 0;
  for (int a : cycle.arcs)
    for (int e : reeb.arcs[a].contour_edges)
      for (int v : graph.edge_vertices[e]) {
        centroid += V.row(v);
        ++count;
      }
  if (count == 0) return {};
  centroid /= static_cast<double>(count);
  std::vector<char> critical(static_cast<size_t>(graph.vertex_count), 0);
  for (int v : reeb.critical_vertices) critical[v] = 1;
  std::vector<char> reachable(static_cast<size_t>(graph.vertex_count), 0);  // has an allowed edge
  for (int e = 0; e < graph.edge_count(); ++e)
    if (weights[e] < kBlocked) reachable[graph.edge_vertices[e][0]] = reachable[graph.edge_vertices[e][1]] = 1;
  const size_t L = cycle.arcs.size();
  std::vector<char> region(static_cast<size_t>(graph.vertex_count), 0);
  auto mark_node = [&](int node, size_t in_arc, size_t out_arc) {
    std::fill(region.begin(), region.end(), 0);
    for (int v : reeb.node_vertices[node]) region[v] = 1;
    if (reeb.node_vertices[node].empty())  // a thin piece with no vertex: the contours around it share its edges
      for (size_t k : {in_arc, out_arc})
        for (int e : reeb.arcs[cycle.arcs[k]].contour_edges)
          for (int v : graph.edge_vertices[e]) region[v] = 1;
  };
  // the vertex of arc k's contour inside the marked region nearest the centroid (critical vertices last: a saddle
  // where a contour splits is an endpoint of both contours)
  auto representative = [&](size_t k) {
    int best = -1;
    double best_d = kBlocked;
    for (int e : reeb.arcs[cycle.arcs[k]].contour_edges)
      for (int v : graph.edge_vertices[e]) {
        if (!region[v] || !reachable[v]) continue;
        const double d = (V.row(v) - centroid).squaredNorm() + (critical[v] ? 1e300 : 0.0);
        if (d < best_d) {
          best_d = d;
          best = v;
        }
      }
    return best;
  };
  // Node i+1 lies between arc i and arc i+1: enter it on arc i's contour, leave it on arc i+1's, staying inside it.
  std::vector<std::vector<int>> inside(L);
  for (size_t i = 0; i < L; ++i) {
    const size_t in_arc = i, out_arc = (i + 1) % L;
    mark_node(cycle.nodes[(i + 1) % L], in_arc, out_arc);
    const int enter = representative(in_arc), leave = representative(out_arc);
    if (enter < 0 || leave < 0) return {};
    inside[i] = path_within(graph, region, enter, leave, weights);
    if (inside[i].empty()) return {};
  }
  // Between node i+1 and node i+2 the walk crosses arc i+1's contour, within the band of edges the contour crosses.
  std::vector<int> walk;
  for (size_t i = 0; i < L; ++i) {
    walk.insert(walk.end(), inside[i].begin(), inside[i].end() - 1);
    const size_t arc = (i + 1) % L;
    std::fill(region.begin(), region.end(), 0);
    for (int e : reeb.arcs[cycle.arcs[arc]].contour_edges)
      for (int v : graph.edge_vertices[e]) region[v] = 1;
    const std::vector<int> crossing =
        path_within(graph, region, inside[i].back(), inside[(i + 1) % L].front(), weights);
    if (crossing.empty()) return {};
    walk.insert(walk.end(), crossing.begin(), crossing.end() - 1);
  }
  return walk;
}

std::vector<int> meridian_walk(const SurfaceGraph& graph, const ReebGraph& reeb, const ReebArc& arc) {
  // consecutive contour edges share a face; their lower endpoints are equal or joined by that face's third edge
  std::vector<int> walk;
  for (int e : arc.contour_edges) {
    int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    const int low = reeb.vertex_rank[a] < reeb.vertex_rank[b] ? a : b;
    if (walk.empty() || walk.back() != low) walk.push_back(low);
  }
  while (walk.size() > 1 && walk.front() == walk.back()) walk.pop_back();
  if (walk.size() < 3) return {};
  // the contour must be closed: every step an edge
  for (size_t i = 0; i < walk.size(); ++i)
    if (find_edge(graph, walk[i], walk[(i + 1) % walk.size()]) < 0) return {};
  return walk;
}

double cycle_length(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& cycle) {
  double length = 0.0;
  for (size_t i = 0; i < cycle.size(); ++i) length += (V.row(cycle[i]) - V.row(cycle[(i + 1) % cycle.size()])).norm();
  return length;
}

}  // namespace genusmap
