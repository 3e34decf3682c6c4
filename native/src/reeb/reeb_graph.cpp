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

namespace {

// Vertices in increasing (value, index) order; fills r.vertex_rank with each vertex's position in it (the symbolic
// perturbation that makes the field generic).
std::vector<int> rank_vertices(const Eigen::VectorXd& f, ReebGraph& r) {
  const int n = static_cast<int>(f.size());
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b] || (f[a] == f[b] && a < b); });
  r.vertex_rank.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) r.vertex_rank[order[i]] = i;
  return order;
}

// Critical vertices, in increasing order: sign changes of rank - rank(v) around v's link, counted per incident face
// (the link edge opposite v); a regular interior vertex has exactly two, a regular boundary vertex one.
std::vector<int> critical_vertices(const SurfaceGraph& graph, const std::vector<int>& rank,
                                   const std::vector<int>& order) {
  const int n = graph.vertex_count;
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
  std::vector<int> critical;
  for (int i = 0; i < n; ++i) {
    const int v = order[i];
    if (changes[v] != (on_boundary[v] ? 1 : 2)) critical.push_back(v);
  }
  if (critical.empty()) throw std::logic_error("internal error: a field without critical vertices");
  return critical;
}

// The level-set sweep's elements and their connectivity. band(v) = #critical ranks below rank(v): critical vertex j
// is the top of band j, and band j + 1 holds the regular vertices between critical j and j + 1; the cut between bands
// j and j + 1 is at rank c_j + 1/2. Elements of a piece (band): vertices, and the segments of edges that span
// several bands; elements of a cut level: the points where edges cross it. A triangle's part between two levels is
// convex, hence connected, so the union over triangles of the elements each has in a piece (or at a level) gives
// the pieces' (contours') components exactly.
class Sweep {
 public:
  Sweep(const SurfaceGraph& graph, const std::vector<int>& rank, const std::vector<int>& critical)
      : graph_(graph), rank_(rank) {
    band.resize(static_cast<size_t>(graph.vertex_count));
    std::vector<int> critical_ranks;
    for (int v : critical) critical_ranks.push_back(rank[v]);
    for (int v = 0; v < graph.vertex_count; ++v)
      band[v] = static_cast<int>(std::lower_bound(critical_ranks.begin(), critical_ranks.end(), rank[v]) -
                                 critical_ranks.begin());
    const int m = graph.edge_count();
    segment_start_.assign(static_cast<size_t>(m) + 1, 0);
    point_start_.assign(static_cast<size_t>(m) + 1, 0);
    for (int e = 0; e < m; ++e) {
      const auto [a, b] = low_high(e);
      segment_start_[e + 1] = segment_start_[e] + std::max(0, band[b] - band[a] - 1);
      point_start_[e + 1] = point_start_[e] + (band[b] - band[a]);
    }
    pieces = UnionFind(static_cast<size_t>(piece_elements()));
    contours = UnionFind(static_cast<size_t>(point_start_[m]));
    for (int face = 0; face < graph.face_count; ++face) join_face(face);
  }

  // an edge's ends, lower rank first
  std::pair<int, int> low_high(int e) const {
    int a = graph_.edge_vertices[e][0], b = graph_.edge_vertices[e][1];
    if (rank_[a] > rank_[b]) std::swap(a, b);
    return {a, b};
  }
  // the element of edge e in band beta (a vertex or a segment), or -1
  int element_in_band(int e, int beta) const {
    const auto [a, b] = low_high(e);
    if (band[a] == beta) return a;
    if (band[b] == beta) return b;
    if (band[a] < beta && beta < band[b]) return graph_.vertex_count + segment_start_[e] + (beta - band[a] - 1);
    return -1;
  }
  // the point where edge e (lower end a) crosses cut `level`
  int point_id(int e, int a, int level) const { return point_start_[e] + (level - band[a]); }
  int piece_elements() const { return graph_.vertex_count + segment_start_.back(); }
  int points() const { return point_start_.back(); }

  std::vector<int> band;
  UnionFind pieces{0};
  UnionFind contours{0};

 private:
  // joins the face's elements in each band it spans, and its points at each level it crosses
  void join_face(int face) {
    const auto& fe = graph_.face_edges[face];
    int lo_band = graph_.vertex_count, hi_band = -1;
    for (int e : fe)
      for (int v : graph_.edge_vertices[e]) {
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

  const SurfaceGraph& graph_;
  const std::vector<int>& rank_;
  std::vector<int> segment_start_, point_start_;  // per edge: offsets of its segments and points
};

// Nodes = the pieces' components (vertices in `order`), arcs = the contours' components (edges in index order).
void nodes_and_arcs(const SurfaceGraph& graph, Sweep& sweep, const std::vector<int>& order, ReebGraph& r) {
  std::vector<int> node_of_root(static_cast<size_t>(sweep.piece_elements()), -1);
  auto node_of = [&](int element, int beta) {
    const int root = sweep.pieces.find(element);
    if (node_of_root[root] < 0) {
      node_of_root[root] = r.node_count();
      r.node_band.push_back(beta);
      r.node_vertices.emplace_back();
    }
    return node_of_root[root];
  };
  r.vertex_node.resize(static_cast<size_t>(graph.vertex_count));
  for (int v : order) {
    r.vertex_node[v] = node_of(v, sweep.band[v]);
    r.node_vertices[r.vertex_node[v]].push_back(v);
  }
  std::vector<int> arc_of_root(static_cast<size_t>(sweep.points()), -1);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const auto [a, b] = sweep.low_high(e);
    for (int level = sweep.band[a]; level < sweep.band[b]; ++level) {
      const int root = sweep.contours.find(sweep.point_id(e, a, level));
      if (arc_of_root[root] < 0) {
        arc_of_root[root] = static_cast<int>(r.arcs.size());
        ReebArc arc;
        arc.level = level;
        arc.lower = node_of(sweep.element_in_band(e, level), level);
        arc.upper = node_of(sweep.element_in_band(e, level + 1), level + 1);
        r.arcs.push_back(std::move(arc));
      }
      r.arcs[arc_of_root[root]].contour_edges.push_back(e);
    }
  }
}

// Orders each contour's edges around it: consecutive crossed edges share a face. An open contour (one that ends on
// the boundary) keeps its edges in index order.
void order_contours(const SurfaceGraph& graph, const Sweep& sweep, ReebGraph& r) {
  std::vector<int> crossed_mark(static_cast<size_t>(graph.edge_count()), -1);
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
            const auto [a, b] = sweep.low_high(g);
            if (sweep.band[a] <= arc.level && arc.level < sweep.band[b]) {
              next = g;
              via = face;
            }
          }
        if (next >= 0) break;
      }
      if (next < 0) break;
      ordered.push_back(next);
      previous_face = via;
      e = next;
    }
    for (int g : arc.contour_edges) crossed_mark[g] = -1;
    if (ordered.size() == count) arc.contour_edges = std::move(ordered);
  }
}

}  // namespace

ReebGraph reeb_graph(const SurfaceGraph& graph, const Eigen::VectorXd& f) {
  if (f.size() != graph.vertex_count) throw std::invalid_argument("reeb_graph: one field value per vertex is needed");
  ReebGraph r;
  const std::vector<int> order = rank_vertices(f, r);
  r.critical_vertices = critical_vertices(graph, r.vertex_rank, order);
  // the surface is cut at one regular level just above each critical rank but the last
  Sweep sweep(graph, r.vertex_rank, r.critical_vertices);
  nodes_and_arcs(graph, sweep, order, r);
  order_contours(graph, sweep, r);
  return r;
}

}  // namespace genusmap
