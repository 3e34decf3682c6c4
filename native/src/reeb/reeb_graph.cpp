#include "genusmap/reeb/reeb_graph.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "common/union_find.h"
#include "genusmap/geometry/graph_primitives.h"

namespace genusmap {

int ReebGraph::loop_count() const {
  UnionFind uf(static_cast<size_t>(node_count()));
  int components = node_count();
  for (const ReebArc& a : arcs) {
    if (uf.find(a.lower) != uf.find(a.upper)) --components;
    uf.unite(a.lower, a.upper);
  }
  return static_cast<int>(arcs.size()) - node_count() + components;
}

std::vector<ReebCycle> ReebGraph::cycle_basis() const {
  const int n = node_count();
  std::vector<std::vector<std::pair<int, int>>> adjacent(static_cast<size_t>(n));  // (arc, other node)
  for (int a = 0; a < static_cast<int>(arcs.size()); ++a) {
    adjacent[arcs[a].lower].push_back({a, arcs[a].upper});
    adjacent[arcs[a].upper].push_back({a, arcs[a].lower});
  }
  std::vector<int> parent(static_cast<size_t>(n), -2), parent_arc(static_cast<size_t>(n), -1), depth(n, 0);
  std::vector<char> tree_arc(arcs.size(), 0);
  for (int root = 0; root < n; ++root) {
    if (parent[root] != -2) continue;
    parent[root] = -1;
    std::vector<int> queue{root};
    for (size_t q = 0; q < queue.size(); ++q) {
      const int u = queue[q];
      for (const auto& [a, w] : adjacent[u]) {
        if (parent[w] != -2) continue;
        parent[w] = u;
        parent_arc[w] = a;
        depth[w] = depth[u] + 1;
        tree_arc[a] = 1;
        queue.push_back(w);
      }
    }
  }
  std::vector<ReebCycle> cycles;
  for (int a = 0; a < static_cast<int>(arcs.size()); ++a) {
    if (tree_arc[a]) continue;
    // tree path from the arc's lower node up to the common ancestor and down to its upper node, closed by the arc
    int x = arcs[a].lower, y = arcs[a].upper;
    std::vector<int> nodes_x, arcs_x, nodes_y, arcs_y;
    while (x != y) {
      if (depth[x] >= depth[y]) {
        nodes_x.push_back(x);
        arcs_x.push_back(parent_arc[x]);
        x = parent[x];
      } else {
        nodes_y.push_back(y);
        arcs_y.push_back(parent_arc[y]);
        y = parent[y];
      }
    }
    ReebCycle cycle;
    cycle.nodes = nodes_x;
    cycle.nodes.push_back(x);
    cycle.nodes.insert(cycle.nodes.end(), nodes_y.rbegin(), nodes_y.rend());
    cycle.arcs = arcs_x;
    cycle.arcs.insert(cycle.arcs.end(), arcs_y.rbegin(), arcs_y.rend());
    cycle.arcs.push_back(a);  // upper -> lower closes it
    cycles.push_back(std::move(cycle));
  }
  return cycles;
}

ReebGraph reeb_graph(const SurfaceGraph& graph, const Eigen::VectorXd& f) {
  const int n = graph.vertex_count;
  if (f.size() != n) throw std::invalid_argument("reeb_graph: one field value per vertex is needed");
  ReebGraph r;
  // 1. ranks (symbolic perturbation)
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b] || (f[a] == f[b] && a < b); });
  r.vertex_rank.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) r.vertex_rank[order[i]] = i;
  const std::vector<int>& rank = r.vertex_rank;

  // 2. critical vertices: sign changes around the link, counted per incident face (the link edge opposite v)
  std::vector<int> changes(static_cast<size_t>(n), 0);
  const std::vector<char> on_boundary = boundary_vertices(graph);
  for (int face = 0; face < graph.face_count; ++face) {
    // the face's vertices from its edges
    int v[3];
    for (int i = 0; i < 3; ++i) {
      const int e = graph.face_edges[face][i];
      const int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
      const int next = graph.face_edges[face][(i + 1) % 3];
      v[i] = (a == graph.edge_vertices[next][0] || a == graph.edge_vertices[next][1]) ? b : a;  // start of side i
    }
    for (int k = 0; k < 3; ++k) {
      const int c = v[k], p = v[(k + 1) % 3], q = v[(k + 2) % 3];
      if ((rank[p] > rank[c]) != (rank[q] > rank[c])) ++changes[c];
    }
  }
  for (int i = 0; i < n; ++i) {
    const int v = order[i];
    if (changes[v] != (on_boundary[v] ? 1 : 2)) r.critical_vertices.push_back(v);
  }
  if (r.critical_vertices.empty()) throw std::logic_error("internal error: a field without critical vertices");
  // cut levels just above each critical rank but the last: band(v) = number of critical ranks below rank(v)
  std::vector<int> critical_ranks;
  for (int v : r.critical_vertices) critical_ranks.push_back(rank[v]);
  auto band_of = [&](int v) {
    return static_cast<int>(std::lower_bound(critical_ranks.begin(), critical_ranks.end(), rank[v]) -
                            critical_ranks.begin());
  };
  // band(v) = #critical ranks below rank(v): critical vertex j is the top of band j, and band j + 1 holds the
  // regular vertices between critical j and j + 1. The cut between bands j and j + 1 is at rank c_j + 1/2.
  std::vector<int> band(static_cast<size_t>(n));
  for (int v = 0; v < n; ++v) band[v] = band_of(v);

  // 3. elements: vertices, edge segments inside a band (edges spanning several bands), contour points at cuts
  const int m = graph.edge_count();
  std::vector<int> segment_start(static_cast<size_t>(m) + 1, 0), point_start(static_cast<size_t>(m) + 1, 0);
  auto low_high = [&](int e) {
    int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    if (rank[a] > rank[b]) std::swap(a, b);
    return std::pair<int, int>(a, b);
  };
  for (int e = 0; e < m; ++e) {
    const auto [a, b] = low_high(e);
    segment_start[e + 1] = segment_start[e] + std::max(0, band[b] - band[a] - 1);
    point_start[e + 1] = point_start[e] + (band[b] - band[a]);
  }
  // element ids: edge e's part in band beta (band[a] < beta < band[b]); its crossing of cut `level`
  auto segment_id = [&](int e, int a, int beta) { return n + segment_start[e] + (beta - band[a] - 1); };
  auto point_id = [&](int e, int a, int level) { return point_start[e] + (level - band[a]); };
  UnionFind pieces(static_cast<size_t>(n + segment_start[m]));
  UnionFind contours(static_cast<size_t>(point_start[m]));
  auto element_in_band = [&](int e, int beta) {  // the element of edge e in band beta, or -1
    const auto [a, b] = low_high(e);
    if (band[a] == beta) return a;
    if (band[b] == beta) return b;
    if (band[a] < beta && beta < band[b]) return segment_id(e, a, beta);
    return -1;
  };
  for (int face = 0; face < graph.face_count; ++face) {
    const auto& fe = graph.face_edges[face];
    int lo_band = n, hi_band = -1;
    for (int e : fe)
      for (int v : graph.edge_vertices[e]) {
        lo_band = std::min(lo_band, band[v]);
        hi_band = std::max(hi_band, band[v]);
      }
    for (int beta = lo_band; beta <= hi_band; ++beta) {
      int first = -1;
      for (int e : fe) {
        const int x = element_in_band(e, beta);
        if (x < 0) continue;
        if (first < 0)
          first = x;
        else
          pieces.unite(first, x);
      }
    }
    for (int level = lo_band; level < hi_band; ++level) {
      int first = -1;
      for (int e : fe) {
        const auto [a, b] = low_high(e);
        if (!(band[a] <= level && level < band[b])) continue;
        const int p = point_id(e, a, level);
        if (first < 0)
          first = p;
        else
          contours.unite(first, p);
      }
    }
  }

  // 4. nodes = piece components; arcs = contour components
  std::vector<int> node_of_root(static_cast<size_t>(n + segment_start[m]), -1);
  auto node_of = [&](int element, int beta) {
    const int root = pieces.find(element);
    if (node_of_root[root] < 0) {
      node_of_root[root] = r.node_count();
      r.node_band.push_back(beta);
      r.node_vertices.emplace_back();
    }
    return node_of_root[root];
  };
  r.vertex_node.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int v = order[i];
    r.vertex_node[v] = node_of(v, band[v]);
    r.node_vertices[r.vertex_node[v]].push_back(v);
  }
  std::vector<int> arc_of_root(static_cast<size_t>(point_start[m]), -1);
  for (int e = 0; e < m; ++e) {
    const auto [a, b] = low_high(e);
    for (int level = band[a]; level < band[b]; ++level) {
      const int root = contours.find(point_id(e, a, level));
      if (arc_of_root[root] < 0) {
        arc_of_root[root] = static_cast<int>(r.arcs.size());
        ReebArc arc;
        arc.level = level;
        arc.lower = node_of(element_in_band(e, level), level);
        arc.upper = node_of(element_in_band(e, level + 1), level + 1);
        r.arcs.push_back(std::move(arc));
      }
      r.arcs[arc_of_root[root]].contour_edges.push_back(e);
    }
  }
  // order each contour's edges around it: consecutive crossed edges share a face
  std::vector<int> crossed_mark(static_cast<size_t>(m), -1);
  for (ReebArc& arc : r.arcs) {
    if (arc.contour_edges.size() < 3) continue;
    for (int e : arc.contour_edges) crossed_mark[e] = arc.level;
    std::vector<int> ordered{arc.contour_edges[0]};
    int previous_face = -1, e = arc.contour_edges[0];
    const size_t count = arc.contour_edges.size();
    for (size_t step = 1; step < count; ++step) {
      int next = -1, via = -1;
      for (int face : graph.edge_faces[e]) {
        if (face < 0 || face == previous_face) continue;
        for (int g : graph.face_edges[face])
          if (g != e && crossed_mark[g] == arc.level) {
            const auto [a, b] = low_high(g);
            if (band[a] <= arc.level && arc.level < band[b]) {
              next = g;
              via = face;
            }
          }
        if (next >= 0) break;
      }
      if (next < 0) break;  // an open contour (it ends on the boundary); keep the order found so far
      ordered.push_back(next);
      previous_face = via;
      e = next;
    }
    for (int g : arc.contour_edges) crossed_mark[g] = -1;
    if (ordered.size() == count) arc.contour_edges = std::move(ordered);
  }
  return r;
}

}  // namespace genusmap
