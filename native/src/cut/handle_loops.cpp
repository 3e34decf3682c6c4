#include "genusmap/cut/handle_loops.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "common/union_find.h"
#include "genusmap/common/parallel_for.h"
#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/cut/min_cut_smoothing.h"
#include "genusmap/field/extremum_constraints.h"
#include "genusmap/field/harmonic_field.h"
#include "genusmap/topology/edge_homology.h"
#include "genusmap/topology/graph_components.h"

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

double cycle_length(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& cycle) {
  double length = 0.0;
  for (size_t i = 0; i < cycle.size(); ++i) length += (V.row(cycle[i]) - V.row(cycle[(i + 1) % cycle.size()])).norm();
  return length;
}

namespace {

// Splits a closed walk (v0 ... vk-1, back to v0; consecutive vertices adjacent) into simple cycles, longest first.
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

// Replaces every step of the closed walk that is not an allowed edge (weights[e] == kBlocked, or no edge) by a
// shortest allowed path (the search stops once it reaches the step's start). `search` has the same weights; it is
// cleared for each detour. Returns an empty walk if some step cannot be routed.
std::vector<int> route_on_allowed_edges(const SurfaceGraph& graph, const std::vector<int>& closed_walk,
                                        const std::vector<double>& weights, GrowingShortestPaths& search) {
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
    search.clear();
    search.add_sources({b}, {a});
    const ShortestPaths& sp = search.paths();
    if (!(sp.distance[a] < kBlocked)) return {};
    const std::vector<int> path = sp.path_to_source(a);  // a ... b
    out.insert(out.end(), path.begin() + 1, path.end() - 1);
  }
  return out;
}

// Shortest path from `from` to `to` (from first, to last) using only edges between vertices of `region`; through the
// whole surface (by `search`, which has the same weights) if the region does not connect them. Empty if unreachable.
std::vector<int> path_within(const SurfaceGraph& graph, const std::vector<int>& region, int from, int to,
                             const std::vector<double>& weights, GrowingShortestPaths& search) {
  if (from == to) return {from};
  std::vector<int> path = shortest_path_within(graph, region, from, to, weights);
  if (!path.empty()) return path;
  search.clear();
  search.add_sources({to}, {from});
  if (!(search.paths().distance[from] < kBlocked)) return {};
  return search.paths().path_to_source(from);
}

// Lee et al.'s closed walk for a Reeb cycle (see the file comment of handle_loops.h). Each path is searched inside
// its node or contour band only, so a walk takes time in proportion to the part of the surface its cycle covers.
std::vector<int> lee_loop_walk(const SurfaceGraph& graph, const Eigen::Ref<const RowMatrixX3d>& V,
                               const ReebGraph& reeb, const ReebCycle& cycle, const std::vector<double>& weights,
                               GrowingShortestPaths& search) {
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
  // the region: a list of vertices, and their stamp (region[v] == stamp) for membership
  std::vector<int> region_list, region(static_cast<size_t>(graph.vertex_count), -1);
  int stamp = 0;
  auto mark_contours = [&](std::initializer_list<size_t> arcs) {
    for (size_t k : arcs)
      for (int e : reeb.arcs[cycle.arcs[k]].contour_edges)
        for (int v : graph.edge_vertices[e])
          if (region[v] != stamp) {
            region[v] = stamp;
            region_list.push_back(v);
          }
  };
  auto mark_node = [&](int node, size_t in_arc, size_t out_arc) {
    ++stamp;
    region_list = reeb.node_vertices[node];
    for (int v : region_list) region[v] = stamp;
    if (region_list.empty())
      mark_contours({in_arc, out_arc});  // a thin piece with no vertex: the contours around
                                         // it share its edges
  };
  // the vertex of arc k's contour inside the marked region nearest the centroid (critical vertices last: a saddle
  // where a contour splits is an endpoint of both contours)
  auto representative = [&](size_t k) {
    int best = -1;
    double best_d = kBlocked;
    for (int e : reeb.arcs[cycle.arcs[k]].contour_edges)
      for (int v : graph.edge_vertices[e]) {
        if (region[v] != stamp || !reachable[v]) continue;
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
    inside[i] = path_within(graph, region_list, enter, leave, weights, search);
    if (inside[i].empty()) return {};
  }
  // Between node i+1 and node i+2 the walk crosses arc i+1's contour, within the band of edges the contour crosses.
  std::vector<int> walk;
  for (size_t i = 0; i < L; ++i) {
    walk.insert(walk.end(), inside[i].begin(), inside[i].end() - 1);
    ++stamp;
    region_list.clear();
    mark_contours({(i + 1) % L});
    const std::vector<int> crossing =
        path_within(graph, region_list, inside[i].back(), inside[(i + 1) % L].front(), weights, search);
    if (crossing.empty()) return {};
    walk.insert(walk.end(), crossing.begin(), crossing.end() - 1);
  }
  return walk;
}

// Para-Graph's meridian: the contour of `arc`, snapped to the edges on its lower side. Empty if the contour is open.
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

// The surface loops are looked for on: the component with its holes closed by cones, so holes add no Reeb loops.
// Loops use only the component's own edges, never a boundary edge (cutting there would cut nothing: the loop would
// act as an arc between boundary points) and never a blocked one; and they keep off boundary vertices: through a
// boundary vertex a loop would pinch the surface against the hole, and on meshes with many small holes that cuts off
// slivers between holes.
struct LoopSurface {
  FilledSurface filled;
  std::unique_ptr<SurfaceGraph> capped;  // the closed surface's graph, built when holes were capped
  const SurfaceGraph* closed = nullptr;  // `capped`, or the component's own graph when it has no hole (not copied)
  const SurfaceGraph& graph() const { return *closed; }
  std::vector<int> edge_in_component;  // per closed-surface edge: the component's edge (-1: a cone edge)
  std::vector<double> weights;         // per closed-surface edge: its length, kBlocked where no loop may go
  std::vector<char> blocked;           // per closed-surface edge: 1 where no loop may go
  std::vector<char> usable;            // per closed-surface vertex: off the boundary, with an edge a loop may use
  // The kind of a loop on the closed surface. The classifier refers to `filled`, so it is made on first use, once the
  // surface has its place (it is not moved after).
  LoopKind kind(const std::vector<int>& loop) const {
    if (!classifier) classifier = std::make_unique<LoopClassifier>(filled.positions, filled.faces);
    return (*classifier)(loop);
  }
  mutable std::unique_ptr<LoopClassifier> classifier;
};

LoopSurface loop_surface(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& g, const std::vector<double>& weights) {
  LoopSurface s;
  s.filled = fill_holes(V, F, g);
  const FilledSurface& filled = s.filled;
  if (filled.cones > 0) s.capped = std::make_unique<SurfaceGraph>(build_surface_graph(filled.positions, filled.faces));
  s.closed = filled.cones > 0 ? s.capped.get() : &g;
  const SurfaceGraph& gc = s.graph();
  s.edge_in_component.assign(static_cast<size_t>(gc.edge_count()), -1);
  s.weights.assign(static_cast<size_t>(gc.edge_count()), kBlocked);
  s.blocked.assign(static_cast<size_t>(gc.edge_count()), 1);
  for (int e = 0; e < gc.edge_count(); ++e) {
    const auto [a, b] = gc.edge_vertices[e];
    if (a >= filled.original_vertices || b >= filled.original_vertices) continue;
    const int original = filled.cones > 0 ? find_edge(g, a, b) : e;
    s.edge_in_component[e] = original;
    if (original < 0 || g.is_boundary(original) || !(weights[original] < kBlocked)) continue;
    s.weights[e] = gc.edge_length[e];
    s.blocked[e] = 0;
  }
  std::vector<char> on_boundary = boundary_vertices(g);  // the cone vertices after them are not
  on_boundary.resize(static_cast<size_t>(gc.vertex_count), 0);
  for (int e = 0; e < gc.edge_count(); ++e)
    if (on_boundary[gc.edge_vertices[e][0]] || on_boundary[gc.edge_vertices[e][1]]) {
      s.weights[e] = kBlocked;
      s.blocked[e] = 1;
    }
  s.usable.assign(static_cast<size_t>(gc.vertex_count), 0);
  for (int e = 0; e < gc.edge_count(); ++e)
    if (!s.blocked[e]) s.usable[gc.edge_vertices[e][0]] = s.usable[gc.edge_vertices[e][1]] = 1;
  for (int v = 0; v < gc.vertex_count; ++v) s.usable[v] = s.usable[v] && !on_boundary[v];
  return s;
}

// Lee: f = 0 at a source, 1 at a sink, the farthest pair. Para-Graph: f = 0 at the source and 1 at the tip of every
// protrusion (constrained extrema with equal values).
// `rank`: per vertex of the component (the closed surface's first vertices), the field factorization's elimination
// step.
Eigen::VectorXd loop_field(const LoopSurface& s, LoopStyle style, std::vector<int>& rank, Stopwatch& clock) {
  const auto seeds = farthest_pair(s.graph());
  clock.lap("seeds");
  std::vector<int> constrained{seeds[0]};
  std::vector<double> values{0.0};
  if (style == LoopStyle::paragraph) {
    for (int tip : protrusion_extrema(s.graph(), seeds[0]).maxima)
      if (tip != seeds[0]) constrained.push_back(tip);
  } else {
    constrained.push_back(seeds[1]);
  }
  values.resize(constrained.size(), 1.0);
  Eigen::VectorXd f = harmonic_field(s.filled.positions, s.filled.faces, s.graph(), constrained, values, &rank);
  if (!rank.empty()) rank.resize(static_cast<size_t>(s.filled.original_vertices));  // the cones' apexes dropped
  clock.lap("field");
  return f;
}

// A loop drawn for a Reeb cycle (or a cotree edge), before the checks.
struct Candidate {
  std::vector<int> vertices;
  LoopSource source;
};

// The loops found so far, as cuts of the closed surface and of the component. Each new loop must cut exactly one more
// handle: the closed surface cut along all the loops stays connected and its genus drops by one per loop. For a loop
// that shares no vertex with the others, connectivity says so. A loop through a vertex of another can keep the
// surface connected and cut no handle (it crosses the other loop there and, inside the cut surface, is an arc
// between two of its boundaries), so for such a loop the genus of the cut surface is counted too. Both are local:
// connectivity from Z2 homology (edge_homology.h: the new cycles the loop closes must have classes independent of
// the loops' cycles), the genus from the Euler characteristic and the boundary walks through the shared vertices,
// in time proportional to the loop and those walks rather than to the surface.
class LoopSet {
 public:
  LoopSet(const SurfaceGraph& component, const LoopSurface& surface, int genus)
      : component_(component), surface_(surface), genus_(genus), search_(surface.graph(), surface.weights) {
    try {
      homology_ = std::make_unique<EdgeHomology>(edge_homology(surface.graph()));
      span_ = std::make_unique<HomologySpan>(surface.graph(), *homology_);
    } catch (const std::invalid_argument&) {  // not one closed orientable surface: every loop is searched
      homology_.reset();
    }
    clear();
  }

  bool independent(const std::vector<int>& cycle) const {
    bool touches = false;
    for (int v : cycle) touches = touches || on_loop_[v];
    const std::vector<int> edges = cycle_edges(surface_.graph(), cycle);
    for (int e : edges)
      if (surface_.blocked[e] || seam_closed_[e]) return false;
    if (span_ && span_->connected()) {
      if (!span_->keeps_parts(cycle, edges)) return false;
    } else if (!keeps_connected(surface_.graph(), seam_closed_, cycle)) {
      return false;
    }
    // through a hole's cone two parts of the component could still meet
    if (surface_.filled.cones > 0 && !keeps_connected(component_, seam_, cycle)) return false;
    return !touches || cut_genus(cycle, edges) == genus_ - static_cast<int>(loops.size()) - 1;
  }

  // Whether the closed surface cut along the loops so far is connected with its genus lowered by one per loop (true
  // for loops added by `independent` checks; a subset of them can fall short where loops cross at vertices).
  bool each_cuts_a_handle() const {
    return keeps_connected(surface_.graph(), seam_closed_, {}) &&
           cut_genus({}, {}) == genus_ - static_cast<int>(loops.size());
  }

  // How many vertices of `cycle` lie on the loops so far.
  int touched(const std::vector<int>& cycle) const {
    int n = 0;
    for (int v : cycle) n += on_loop_[v];
    return n;
  }

  // Per closed-surface edge: its length, kBlocked where no loop may go or on a loop so far.
  const std::vector<double>& weights() const { return weights_; }
  // A search over the closed surface with those weights (one edge graph for every walk; cleared before each use).
  GrowingShortestPaths& search() const { return search_; }
  // Per closed-surface edge: 1 on a loop so far.
  const std::vector<char>& seam() const { return seam_closed_; }
  // Per closed-surface vertex: a loop may pass through it.
  const std::vector<char>& usable() const { return surface_.usable; }

  // What a smoothed loop may not cross: the edges no loop may use, and the loops so far.
  std::vector<char> fixed_edges() const {
    std::vector<char> fixed = surface_.blocked;
    for (size_t e = 0; e < fixed.size(); ++e) fixed[e] = fixed[e] || seam_closed_[e];
    return fixed;
  }

  void add(HandleLoop loop) {
    const std::vector<int> edges = cycle_edges(surface_.graph(), loop.vertices);
    if (span_) cut_boundaries_ = boundaries_with(loop.vertices, edges);
    loop_vertices_ += static_cast<int>(loop.vertices.size()) - touched(loop.vertices);
    loop_edges_ += static_cast<int>(edges.size());
    for (int e : edges) {
      seam_closed_[e] = 1;
      seam_[surface_.edge_in_component[e]] = 1;
      weights_[e] = kBlocked;
      search_.set_weight(e, kBlocked);
      search_blocked_.push_back(e);
    }
    if (span_) span_->add(edges);
    for (int v : loop.vertices) on_loop_[v] = 1;
    loops.push_back(std::move(loop));
  }

  // The loops `loops` instead of the ones so far (in their order, each added as by `add`).
  void assign(const std::vector<HandleLoop>& loops) {
    clear();
    for (const HandleLoop& loop : loops) add(loop);
  }

  void clear() {
    seam_closed_.assign(static_cast<size_t>(surface_.graph().edge_count()), 0);
    seam_.assign(static_cast<size_t>(component_.edge_count()), 0);
    on_loop_.assign(static_cast<size_t>(surface_.graph().vertex_count), 0);
    for (int e : search_blocked_) search_.set_weight(e, surface_.weights[e]);  // the loops may have been moved out
    search_blocked_.clear();
    weights_ = surface_.weights;
    if (span_) span_->clear();
    edge_mark_.assign(static_cast<size_t>(surface_.graph().edge_count()), 0);
    dart_mark_.assign(2 * static_cast<size_t>(surface_.graph().edge_count()), 0);
    cut_boundaries_ = loop_vertices_ = loop_edges_ = 0;
    loops.clear();
  }

  std::vector<HandleLoop> loops;

 private:
  // Genus of the closed surface cut along the loops and `cycle` (whose `edges` no loop uses), assumed connected:
  // from its Euler characteristic (the surface's minus the loops' graph's) and its boundary count. Where the surface
  // is not one closed orientable surface (no homology, so no local counts), the surface is cut open and counted.
  int cut_genus(const std::vector<int>& cycle, const std::vector<int>& edges) const {
    if (!span_) {
      std::vector<char> seam = seam_closed_;
      for (int e : edges) seam[e] = 1;
      const CutMesh cut = cut_open(surface_.filled.positions, surface_.filled.faces, surface_.graph(), seam, false);
      const GraphComponents c = graph_components(build_surface_graph(cut.positions, cut.faces));
      if (c.components.size() != 1) return -1;
      return (2 - c.components[0].euler_characteristic - c.components[0].boundary_loops) / 2;
    }
    const int graph_chi =
        loop_vertices_ + static_cast<int>(cycle.size()) - touched(cycle) - loop_edges_ - static_cast<int>(edges.size());
    const int chi = 2 - 2 * genus_ - graph_chi;
    return (2 - chi - boundaries_with(cycle, edges)) / 2;
  }

  // Boundary loops of the closed surface cut along the loops and `cycle`. A cycle through no loop vertex adds its two
  // sides. Otherwise only the boundary walks through the shared vertices change: those of the loops alone are
  // replaced by those with the cycle, each traced around the loops' edges (time in proportion to their length).
  int boundaries_with(const std::vector<int>& cycle, const std::vector<int>& edges) const {
    if (cycle.empty()) return cut_boundaries_;
    std::vector<int> shared;
    for (int v : cycle)
      if (on_loop_[v]) shared.push_back(v);
    if (shared.empty()) return cut_boundaries_ + 2;
    const int mark = ++stamp_;
    for (int e : edges) edge_mark_[e] = mark;
    const int before = walks_through(shared, [&](int e) { return seam_closed_[e] != 0; });
    const int after = walks_through(shared, [&](int e) { return seam_closed_[e] || edge_mark_[e] == mark; });
    return cut_boundaries_ - before + after;
  }

  // Boundary walks of the cut along the edges `seam` accepts that pass through `vertices`: orbits of the darts
  // (an edge with a direction) under "go along the edge, then turn around its end to the next seam edge".
  template <class Seam>
  int walks_through(const std::vector<int>& vertices, const Seam& seam) const {
    const SurfaceGraph& g = surface_.graph();
    const RowMatrixX3i& F = surface_.filled.faces;
    const int mark = ++stamp_;
    auto dart = [&](int e, int from) { return 2 * e + (g.edge_vertices[e][0] == from ? 0 : 1); };
    // the seam edge after e (which arrives at v) turning around v through the faces
    auto turn = [&](int e, int v) {
      int f = g.edge_vertices[e][0] == v ? g.edge_faces[e][0] : g.edge_faces[e][1];  // e leaves v in f
      for (int step = 0; step <= g.vertex_edge_start[v + 1] - g.vertex_edge_start[v]; ++step) {
        const int c = F(f, 0) == v ? 0 : F(f, 1) == v ? 1 : 2;
        const int next = g.face_edges[f][(c + 2) % 3];  // enters v in f, leaves v in the face across it
        if (seam(next)) return next;
        f = g.other_face(next, f);
      }
      throw std::logic_error("internal error: a loop vertex without its loop's edges");
    };
    int walks = 0;
    for (int v : vertices)
      for (int k = g.vertex_edge_start[v]; k < g.vertex_edge_start[v + 1]; ++k) {
        const int first = g.vertex_edges[k];
        if (!seam(first) || dart_mark_[dart(first, v)] == mark) continue;
        ++walks;
        int e = first, from = v;
        do {
          dart_mark_[dart(e, from)] = mark;
          const int to = g.other_vertex(e, from);
          e = turn(e, to);
          from = to;
        } while (!(e == first && from == v));
      }
    return walks;
  }

  const SurfaceGraph& component_;
  const LoopSurface& surface_;
  int genus_;
  mutable GrowingShortestPaths search_;     // see search()
  std::vector<int> search_blocked_;         // the loops' edges, blocked in search_
  std::unique_ptr<EdgeHomology> homology_;  // of the closed surface
  std::unique_ptr<HomologySpan> span_;      // of the loops so far
  std::vector<char> seam_closed_, seam_, on_loop_;
  std::vector<double> weights_;
  int cut_boundaries_ = 0, loop_vertices_ = 0, loop_edges_ = 0;  // of the closed surface cut along the loops
  mutable std::vector<int> edge_mark_, dart_mark_;               // scratch of boundaries_with, by stamp
  mutable int stamp_ = 0;
};

// The simple cycles of a Reeb cycle's loops, in the order they are tried. Lee: one walk around the cycle.
// Para-Graph: the meridian on the closing arc, else on another of its arcs. The chosen style's loops come first; the
// other style's loops of the same Reeb cycle follow, for when the first are not independent of the loops already cut
// (Lee's loops share tree paths of the Reeb graph). No path runs along an edge of the loops already found.
std::vector<Candidate> candidate_cycles(const LoopSurface& s, const LoopSet& set, const ReebGraph& reeb,
                                        const ReebCycle& cycle, bool lee_first) {
  std::vector<Candidate> walks;
  auto add_lee = [&] {
    walks.push_back(
        {lee_loop_walk(s.graph(), s.filled.positions, reeb, cycle, set.weights(), set.search()), LoopSource::lee_walk});
  };
  auto add_meridians = [&] {
    for (auto it = cycle.arcs.rbegin(); it != cycle.arcs.rend(); ++it)
      walks.push_back({meridian_walk(s.graph(), reeb, reeb.arcs[*it]), LoopSource::meridian});
  };
  if (lee_first) {
    add_lee();
    add_meridians();
  } else {
    add_meridians();
    add_lee();
  }
  std::vector<Candidate> cycles;
  for (Candidate& walk : walks) {
    // a contour can cross a closed hole: leave out the vertices no loop may use (cones, boundary corners with only
    // boundary edges) and route around them instead
    std::vector<int>& w = walk.vertices;
    w.erase(std::remove_if(w.begin(), w.end(), [&](int v) { return !set.usable()[v]; }), w.end());
    if (w.size() < 3) continue;
    w = route_on_allowed_edges(s.graph(), w, set.weights(), set.search());
    for (std::vector<int>& c : simple_cycles(w)) cycles.push_back({std::move(c), walk.source});
  }
  return cycles;
}

// Adds the first candidate that passes the checks, smoothed when its smoothing passes them too. False if none does.
bool take_loop(LoopSet& set, const LoopSurface& s, std::vector<Candidate>& cycles, int reeb_cycle,
               const HandleLoopOptions& options, Stopwatch& clock) {
  if (options.prefer_tunnels || options.prefer_handles) {
    const LoopKind first = options.prefer_tunnels ? LoopKind::tunnel : LoopKind::handle;
    std::stable_partition(cycles.begin(), cycles.end(),
                          [&](const Candidate& c) { return s.kind(c.vertices) == first; });
  }
  for (Candidate& cycle : cycles) {
    if (!set.independent(cycle.vertices)) continue;
    HandleLoop loop;
    loop.vertices = cycle.vertices;
    loop.source = cycle.source;
    loop.reeb_cycle = reeb_cycle;
    clock.lap("loops");
    if (options.smoothing) {
      std::vector<int> smooth = min_cut_smoothing(s.graph(), s.filled.positions, s.filled.faces, cycle.vertices,
                                                  set.fixed_edges(), options.smoothing_options);
      if (smooth != cycle.vertices && set.independent(smooth)) {
        loop.vertices = std::move(smooth);
        loop.smoothed = true;
      }
      clock.lap("smoothing");
    }
    loop.kind = s.kind(loop.vertices);
    set.add(std::move(loop));
    return true;
  }
  return false;
}

// Loops of a tree-cotree decomposition of the closed surface cut open along the loops so far (so that no loop of it
// crosses them; it may touch them from one side): a shortest-path tree over the cut surface's edges a loop may use,
// a spanning tree of the dual graph (with a node for the outside) crossing every other edge first, and for each edge in
// neither tree the cycle it closes in the primal tree. These cycles generate the first homology of the cut surface,
// so while it has a handle, some of them cut it. Their simple cycles in the closed surface's numbering, those with the
// fewest vertices on the loops so far first (they leave the most room for the next loops), then shortest first.
struct LoopCut {
  CutMesh cut;                // the closed surface cut open along the loops so far
  SurfaceGraph g;             // of `cut`
  std::vector<char> rim;      // per cut vertex: on the cut's boundary
  std::vector<int> original;  // per cut edge: the closed surface's edge
};

LoopCut loop_cut(const LoopSurface& s, const LoopSet& set) {
  LoopCut lc;
  lc.cut = cut_open(s.filled.positions, s.filled.faces, s.graph(), set.seam(), false);
  lc.g = build_surface_graph(lc.cut.positions, lc.cut.faces);
  lc.rim = boundary_vertices(lc.g);
  lc.original.resize(static_cast<size_t>(lc.g.edge_count()));
  for (int e = 0; e < lc.g.edge_count(); ++e)
    lc.original[e] = find_edge(s.graph(), lc.cut.vertex_origin[lc.g.edge_vertices[e][0]],
                               lc.cut.vertex_origin[lc.g.edge_vertices[e][1]]);
  return lc;
}

// The cycle an edge (a, b) outside a shortest-path tree closes: a, up the tree to the ends' common ancestor, down to b.
std::vector<int> tree_cycle(const ShortestPaths& tree, int a, int b) {
  std::vector<int> up_a = tree.path_to_source(a), up_b = tree.path_to_source(b);
  while (up_a.size() > 1 && up_b.size() > 1 && up_a[up_a.size() - 2] == up_b[up_b.size() - 2]) {
    up_a.pop_back();
    up_b.pop_back();
  }
  std::vector<int> cycle(up_a.begin(), up_a.end());
  cycle.insert(cycle.end(), up_b.rbegin() + 1, up_b.rend());
  return cycle;
}

std::vector<Candidate> cotree_cycles(const LoopSurface& s, const LoopSet& set, bool keep_inside, const LoopCut& lc) {
  const CutMesh& cut = lc.cut;
  const SurfaceGraph& g = lc.g;
  // The tree may run along the cut's boundary (else it could not span the surface), but only where it must: a
  // boundary edge (keep_inside: any edge at a boundary vertex) weighs more than all interior edges together. Kept
  // inside, the tree's paths and the loops pass each vertex once (a boundary vertex of the cut surface is one of the
  // copies of a loop's vertex); on a coarse surface the interior alone may hold no loop. The loops close over
  // interior edges only.
  double total = 0.0;
  for (double l : g.edge_length) total += l;
  const std::vector<char>& rim = lc.rim;
  std::vector<double> w(static_cast<size_t>(g.edge_count()), kBlocked);
  for (int e = 0; e < g.edge_count(); ++e) {
    if (keep_inside ? rim[g.edge_vertices[e][0]] || rim[g.edge_vertices[e][1]] : g.is_boundary(e)) {
      w[e] = total + g.edge_length[e];
      continue;
    }
    const int original = lc.original[e];
    if (original >= 0 && set.usable()[s.graph().edge_vertices[original][0]] &&
        set.usable()[s.graph().edge_vertices[original][1]])
      w[e] = set.weights()[original];
  }
  int root = -1;
  for (int e = 0; e < g.edge_count() && root < 0; ++e)
    if (w[e] < total) root = g.edge_vertices[e][0];
  if (root < 0) return {};
  const ShortestPaths tree = shortest_paths(g, {root}, w);
  auto in_tree = [&](int e) {
    const auto [a, b] = g.edge_vertices[e];
    return (tree.predecessor[a] == b && a != root) || (tree.predecessor[b] == a && b != root);
  };
  // the dual graph: a node per face and one for the outside, which every boundary edge joins to its face
  const int outside = g.face_count;
  UnionFind dual(static_cast<size_t>(g.face_count) + 1);
  std::vector<int> rest;
  for (int e = 0; e < g.edge_count(); ++e) {
    if (in_tree(e)) continue;
    if (g.is_boundary(e)) {
      dual.unite(std::max(g.edge_faces[e][0], g.edge_faces[e][1]), outside);
      continue;
    }
    const auto [a, b] = g.edge_vertices[e];
    if (w[e] < total && tree.distance[a] < kBlocked && tree.distance[b] < kBlocked)
      rest.push_back(e);
    else
      dual.unite(g.edge_faces[e][0], g.edge_faces[e][1]);
  }
  std::vector<std::pair<std::pair<int, double>, std::vector<int>>> loops;
  for (int e : rest) {
    const int f0 = g.edge_faces[e][0], f1 = g.edge_faces[e][1];
    if (dual.find(f0) != dual.find(f1)) {
      dual.unite(f0, f1);
      continue;
    }
    std::vector<int> cycle = tree_cycle(tree, g.edge_vertices[e][0], g.edge_vertices[e][1]);
    // two copies of a loop's vertex make the cycle pass that vertex twice: each of its simple cycles is a candidate
    for (int& v : cycle) v = cut.vertex_origin[v];
    for (std::vector<int>& c : simple_cycles(cycle)) {
      const double length = cycle_length(s.filled.positions, c);
      loops.push_back({{set.touched(c), length}, std::move(c)});
    }
  }
  std::stable_sort(loops.begin(), loops.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<Candidate> out;
  for (auto& [length, cycle] : loops) out.push_back({std::move(cycle), LoopSource::cotree});
  return out;
}

// Adds cotree loops one at a time, each on the surface cut along all loops so far, until there are `genus` loops or
// no cotree loop passes the checks.
void add_cotree_loops(LoopSet& set, const LoopSurface& s, int genus, const HandleLoopOptions& options,
                      Stopwatch& clock) {
  while (static_cast<int>(set.loops.size()) < genus) {
    const LoopCut lc = loop_cut(s, set);
    std::vector<Candidate> cycles = cotree_cycles(s, set, true, lc);
    // the loops that may run along the cut's boundary are drawn only if none kept inside passes (unless a kind is
    // preferred: then all are ordered together)
    const bool ordered = options.prefer_tunnels || options.prefer_handles;
    bool taken = !ordered && !cycles.empty() && take_loop(set, s, cycles, -1, options, clock);
    if (!taken) {
      std::vector<Candidate> more = cotree_cycles(s, set, false, lc);
      if (ordered)
        cycles.insert(cycles.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
      else
        cycles = std::move(more);
      taken = !cycles.empty() && take_loop(set, s, cycles, -1, options, clock);
    }
    if (!taken) return;
    clock.lap("loops");
  }
}

// Short loops through many roots, for a surface so coarse that the Reeb loops crowd its vertices (a lattice of bars one
// cell thick, whose every vertex is a corner of a joint). From each root: the shortest-path tree over the edges a loop
// may use, the dual spanning tree that crosses the edges closing the longest tree cycles first, and the cycles that
// the edges in neither tree close: the shortest system of loops through the root (Erickson and Whittlesey 2005), 2g
// cycles spanning the first homology. Taken from every root (on a large surface from evenly spaced ones, as many as
// the budgets below allow), they hold each handle's shortest loops, such as a thin bar's ring, which leave the most
// room for the other handles' loops. Distinct cycles, shortest first.
constexpr size_t kShortCycleBudget = 400000;     // cycles drawn, over all roots
constexpr size_t kShortSearchBudget = 10000000;  // edges searched, over all roots
constexpr size_t kRootsPerThread = 32;           // fewer roots than this per core run on the caller's thread alone

std::vector<Candidate> short_cycles(const LoopSurface& s, int genus) {
  const SurfaceGraph& g = s.graph();
  std::vector<int> usable;
  for (int v = 0; v < g.vertex_count; ++v)
    if (s.usable[v]) usable.push_back(v);
  if (usable.empty() || genus <= 0) return {};
  const size_t budget = std::min(kShortCycleBudget / (2 * static_cast<size_t>(genus)),
                                 kShortSearchBudget / static_cast<size_t>(g.edge_count()));
  const size_t roots = std::min(usable.size(), std::max<size_t>(1, budget));
  // s.weights block every edge at an unusable vertex already (loop_surface); one edge graph serves every root. The
  // roots are independent: blocks of them run on the machine's cores, and the cycles found are sorted below, so
  // the result does not depend on the blocks.
  const std::vector<double>& w = s.weights;
  constexpr size_t kBlocks = 16;
  std::vector<std::vector<std::pair<double, std::vector<int>>>> found_in(kBlocks);
  parallel_blocks(
      roots, kBlocks,
      [&](size_t block, size_t begin, size_t end) {
        if (begin == end) return;
        GrowingShortestPaths search(g, w);
        std::vector<std::pair<double, int>> closing;  // (tree cycle length, edge) of the edges outside the tree
        for (size_t r = begin; r < end; ++r) {
          const int root = usable[r * usable.size() / roots];
          search.clear();
          search.add_sources({root});
          const ShortestPaths& tree = search.paths();
          auto in_tree = [&](int e) {
            const auto [a, b] = g.edge_vertices[e];
            return (tree.predecessor[a] == b && a != root) || (tree.predecessor[b] == a && b != root);
          };
          UnionFind dual(static_cast<size_t>(g.face_count));
          closing.clear();
          for (int e = 0; e < g.edge_count(); ++e) {
            if (in_tree(e) || g.is_boundary(e)) continue;  // (the surface is closed: its holes are capped)
            const auto [a, b] = g.edge_vertices[e];
            if (w[e] < kBlocked && tree.distance[a] < kBlocked && tree.distance[b] < kBlocked)
              closing.push_back({tree.distance[a] + tree.distance[b] + w[e], e});
            else
              dual.unite(g.edge_faces[e][0], g.edge_faces[e][1]);  // crossed by the dual tree first: it closes no loop
          }
          std::sort(closing.begin(), closing.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
          for (const auto& [length, e] : closing) {
            const int f0 = g.edge_faces[e][0], f1 = g.edge_faces[e][1];
            if (dual.find(f0) != dual.find(f1)) {
              dual.unite(f0, f1);
              continue;
            }
            std::vector<int> cycle = tree_cycle(tree, g.edge_vertices[e][0], g.edge_vertices[e][1]);
            if (cycle.size() < 3) continue;
            // one way of writing each cycle: from its least vertex, towards the lesser of that vertex's neighbours
            std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
            if (cycle.back() < cycle[1]) std::reverse(cycle.begin() + 1, cycle.end());
            found_in[block].push_back({cycle_length(s.filled.positions, cycle), std::move(cycle)});
          }
        }
      },
      kRootsPerThread);
  std::vector<std::pair<double, std::vector<int>>> found;
  for (auto& part : found_in)
    for (auto& c : part) found.push_back(std::move(c));
  std::sort(found.begin(), found.end());
  found.erase(
      std::unique(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.second == y.second; }),
      found.end());
  std::vector<Candidate> out;
  out.reserve(found.size());
  for (auto& [length, cycle] : found) out.push_back({std::move(cycle), LoopSource::cotree});
  return out;
}

}  // namespace

struct ShortCycleMemo::Data {
  RowMatrixX3d positions;
  RowMatrixX3i faces;
  std::vector<double> weights;
  std::vector<char> usable;
  int genus = -1;
  std::vector<Candidate> cycles;
  bool holds(const LoopSurface& s, int g) const {
    return g == genus && s.weights == weights && s.usable == usable && s.filled.faces.rows() == faces.rows() &&
           s.filled.positions.rows() == positions.rows() && s.filled.faces == faces && s.filled.positions == positions;
  }
};
ShortCycleMemo::ShortCycleMemo() = default;
ShortCycleMemo::~ShortCycleMemo() = default;
void ShortCycleMemo::clear() { data.reset(); }

namespace {

// short_cycles, or the memo's copy of them for the same surface.
std::vector<Candidate> memoised_short_cycles(const LoopSurface& s, int genus, ShortCycleMemo* memo) {
  if (!memo) return short_cycles(s, genus);
  if (memo->data && memo->data->holds(s, genus)) return memo->data->cycles;
  memo->data = std::make_unique<ShortCycleMemo::Data>(
      ShortCycleMemo::Data{s.filled.positions, s.filled.faces, s.weights, s.usable, genus, short_cycles(s, genus)});
  return memo->data->cycles;
}

// Adds the short cycles that pass the checks, shortest first, until there are `genus` loops.
void add_short_loops(LoopSet& set, const LoopSurface& s, int genus, const HandleLoopOptions& options,
                     ShortCycleMemo* memo, Stopwatch& clock) {
  std::vector<Candidate> cycles = memoised_short_cycles(s, genus, memo);
  clock.lap("loops");
  for (Candidate& c : cycles) {
    if (static_cast<int>(set.loops.size()) >= genus) return;
    std::vector<Candidate> one{std::move(c)};
    take_loop(set, s, one, -1, options, clock);
  }
}

// Completes the loops when some handle got none from its Reeb cycle. Cotree loops first; the cut surface always has
// a non-separating cycle while its genus is above zero, but on a coarse mesh the loops so far can cover so many of
// its vertices that every such cycle runs along a loop's edge or through two copies of one vertex. Then one loop is
// taken out and the cotree loops are drawn again on the surface cut along the others (if those still cut one handle
// each); the first removal that ends with more loops than before is kept, and this repeats while it helps. Each
// removal tried redraws on a cut of the whole surface, so at most kRemovalsPerHandle per handle are tried in all (time
// in proportion to the genus times the surface); then the caller's next route takes over.
constexpr int kRemovalsPerHandle = 4;

void complete_with_cotree_loops(LoopSet& set, const LoopSurface& s, int genus, const HandleLoopOptions& options,
                                Stopwatch& clock) {
  int removals = kRemovalsPerHandle * genus + 64;
  add_cotree_loops(set, s, genus, options, clock);
  while (static_cast<int>(set.loops.size()) < genus) {
    const std::vector<HandleLoop> before = set.loops;
    // First the loops that the rejected cotree cycles run along (without that loop, such a cycle may cut its
    // handle), most often hit first, then the others, latest first.
    std::vector<int> owner(static_cast<size_t>(s.graph().edge_count()), -1);
    for (size_t k = 0; k < before.size(); ++k)
      for (int e : cycle_edges(s.graph(), before[k].vertices)) owner[e] = static_cast<int>(k);
    std::vector<int> hits(before.size(), 0);
    const LoopCut lc = loop_cut(s, set);
    for (bool keep_inside : {true, false})
      for (const Candidate& c : cotree_cycles(s, set, keep_inside, lc)) {
        std::vector<int> hit;
        for (int e : cycle_edges(s.graph(), c.vertices))
          if (owner[e] >= 0) hit.push_back(owner[e]);
        std::sort(hit.begin(), hit.end());
        hit.erase(std::unique(hit.begin(), hit.end()), hit.end());
        for (int k : hit) ++hits[k];
      }
    std::vector<std::pair<int, size_t>> order;
    for (size_t k = 0; k < before.size(); ++k) order.push_back({-hits[k], before.size() - 1 - k});
    std::sort(order.begin(), order.end());
    bool improved = false;
    for (size_t i = 0; i < order.size() && !improved && removals > 0; ++i, --removals) {
      const size_t out = before.size() - 1 - order[i].second;
      set.clear();
      for (size_t k = 0; k < before.size(); ++k)
        if (k != out) set.add(before[k]);
      if (!set.each_cuts_a_handle()) continue;
      add_cotree_loops(set, s, genus, options, clock);
      improved = set.loops.size() > before.size();
    }
    if (!improved) {
      set.assign(before);
      return;
    }
  }
}

// Completes the loops when some handle got none from its Reeb cycle, keeping the route with the most loops: cotree
// loops of the surface the Reeb loops leave, with the exchange search of complete_with_cotree_loops; where that falls
// short, cotree loops alone, completed the same way (the Reeb loops can sit so that no completion of them exists); and
// where that falls short too (on a coarse mesh every route's first loops crowd the vertices the last ones need), the
// shortest loops from scratch, completed the same way.
void complete_loops(LoopSet& set, const LoopSurface& s, int genus, const HandleLoopOptions& options,
                    ShortCycleMemo* memo, Stopwatch& clock) {
  auto full = [&] { return static_cast<int>(set.loops.size()) >= genus; };
  complete_with_cotree_loops(set, s, genus, options, clock);
  std::vector<HandleLoop> best;
  for (int route = 0; route < 2 && !full(); ++route) {
    if (set.loops.size() > best.size()) best = set.loops;
    set.clear();
    if (route == 1) add_short_loops(set, s, genus, options, memo, clock);
    complete_with_cotree_loops(set, s, genus, options, clock);
  }
  if (!full() && set.loops.size() <= best.size()) set.assign(best);
}

}  // namespace

HandleLoops handle_loops(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph, const HandleLoopOptions& options, const std::vector<char>& blocked,
                         ShortCycleMemo* memo) {
  if (!blocked.empty() && blocked.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("handle_loops: blocked has " + std::to_string(blocked.size()) +
                                " entries but the surface has " + std::to_string(graph.edge_count()) + " edges");
  HandleLoops result;
  Stopwatch clock(result.timings);
  result.boundary_loops = static_cast<int>(boundary_loops(graph).size());
  result.genus = (2 - euler_characteristic(graph) - result.boundary_loops) / 2;
  if (result.genus <= 0) return result;
  std::vector<double> weights(graph.edge_length);
  for (size_t e = 0; e < blocked.size(); ++e)
    if (blocked[e]) weights[e] = kBlocked;
  const LoopSurface surface = loop_surface(V, F, graph, weights);
  const Eigen::VectorXd f = loop_field(surface, options.style, result.field_rank, clock);
  const ReebGraph reeb = reeb_graph(surface.graph(), f);
  result.reeb_loops = reeb.loop_count();
  result.critical_points = static_cast<int>(reeb.critical_vertices.size());
  clock.lap("reeb");
  const std::vector<ReebCycle> reeb_cycles = reeb.cycle_basis();
  // Two passes: the chosen style first; if its loops leave some handle uncut (an early loop can make a later cycle's
  // loops dependent), everything is redone with the other style first, and the pass with more loops is kept.
  LoopSet set(graph, surface, result.genus);
  std::vector<HandleLoop> first_pass;
  for (int pass = 0; pass < 2 && static_cast<int>(set.loops.size()) < result.genus; ++pass) {
    const bool lee_first = (options.style == LoopStyle::lee) == (pass == 0);
    first_pass = std::move(set.loops);
    set.clear();
    for (size_t c = 0; c < reeb_cycles.size() && static_cast<int>(set.loops.size()) < result.genus; ++c) {
      std::vector<Candidate> cycles = candidate_cycles(surface, set, reeb, reeb_cycles[c], lee_first);
      take_loop(set, surface, cycles, static_cast<int>(c), options, clock);
      clock.lap("loops");
    }
  }
  if (first_pass.size() > set.loops.size()) set.assign(first_pass);
  complete_loops(set, surface, result.genus, options, memo, clock);
  result.loops = std::move(set.loops);
  return result;
}

HandleLoops handle_loops(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const HandleLoopOptions& options) {
  return handle_loops(V, F, build_surface_graph(V, F), options);
}

}  // namespace genusmap
