#include "genusmap/sphere/handle_strip.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <unordered_map>
#include <unordered_set>

namespace genusmap {

namespace {

// Everything here touches only the strip and its surroundings (hash sets, a Dijkstra that stops at the growth
// distance), so a strip costs in proportion to its size, not the surface's: removing a hundred handles of a large
// mesh grows a hundred small strips.
using FaceSet = std::unordered_set<int>;

// The faces around vertex v, each once.
void faces_around(const SurfaceGraph& graph, int v, std::vector<int>& out) {
  out.clear();
  for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j)
    for (int f : graph.edge_faces[graph.vertex_edges[j]])
      if (f >= 0 && std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
}

double corner_angle(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, int f, int v) {
  int c = 0;
  while (F(f, c) != v) ++c;
  const Eigen::RowVector3d a = V.row(F(f, (c + 1) % 3)) - V.row(v), b = V.row(F(f, (c + 2) % 3)) - V.row(v);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Graph distances from the loop (edge lengths), settled outwards until every vertex of the loop's one-ring faces is
// settled (their largest distance is the growth distance per step, `ring`) and then up to `steps` times that.
std::unordered_map<int, double> loop_distances(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                               const std::vector<int>& loop, const FaceSet& near_loop, double steps,
                                               double& ring) {
  std::unordered_set<int> ring_vertices;
  for (int f : near_loop)
    for (int c = 0; c < 3; ++c) ring_vertices.insert(F(f, c));
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  std::unordered_map<int, double> tentative, settled;
  for (int v : loop) {
    tentative[v] = 0.0;
    queue.push({0.0, v});
  }
  size_t ring_left = ring_vertices.size();
  double bound = std::numeric_limits<double>::infinity();
  ring = 0.0;
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    if (d > bound) break;
    queue.pop();
    if (settled.count(v)) continue;
    settled[v] = d;
    if (ring_vertices.count(v)) {
      ring = std::max(ring, d);
      if (--ring_left == 0) bound = steps * ring;
    }
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
      const int e = graph.vertex_edges[j], u = graph.other_vertex(e, v);
      const double du = d + graph.edge_length[e];
      if (settled.count(u)) continue;
      auto it = tentative.find(u);
      if (it == tentative.end() || du < it->second) {
        tentative[u] = du;
        queue.push({du, u});
      }
    }
  }
  return settled;
}

// The strip `strip` as an annulus: connected, Euler characteristic 0, two simple boundary loops, no blocked vertex,
// the loop's vertices inside. Returns false with the reason otherwise; fills `out`.
bool check_annulus(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph, const FaceSet& strip,
                   const std::vector<int>& loop, const std::vector<char>& blocked, HandleStrip& out, std::string& why) {
  out.faces.assign(strip.begin(), strip.end());
  std::sort(out.faces.begin(), out.faces.end());
  if (out.faces.empty()) return why = "the strip is empty", false;
  // connected
  std::unordered_set<int> seen{out.faces.front()};
  std::vector<int> stack{out.faces.front()};
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    for (int e : graph.face_edges[f]) {
      const int g = graph.other_face(e, f);
      if (g >= 0 && strip.count(g) && seen.insert(g).second) stack.push_back(g);
    }
  }
  if (seen.size() != out.faces.size()) return why = "the strip falls apart", false;
  // vertices, edges, boundary edges
  std::unordered_set<int> vertices, edges;
  for (int f : out.faces) {
    for (int c = 0; c < 3; ++c) {
      const int v = F(f, c);
      vertices.insert(v);
      if (!blocked.empty() && blocked[v]) return why = "the strip reaches another handle's strip or cap", false;
    }
    for (int e : graph.face_edges[f]) edges.insert(e);
  }
  std::unordered_map<int, int> next;  // boundary vertex -> the next one, as the remaining face runs the edge
  std::unordered_map<int, int> boundary_degree;
  for (int e : edges) {
    const int f0 = graph.edge_faces[e][0], f1 = graph.edge_faces[e][1];
    const bool s0 = f0 >= 0 && strip.count(f0), s1 = f1 >= 0 && strip.count(f1);
    if (s0 && s1) continue;
    if (f0 < 0 || f1 < 0) return why = "the strip reaches a boundary of the surface", false;
    // edge_faces[e][0] runs a -> b: if it stays, the hole runs a -> b
    const int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    const int from = s0 ? b : a, to = s0 ? a : b;
    ++boundary_degree[a], ++boundary_degree[b];
    if (!next.emplace(from, to).second) return why = "a boundary of the strip touches itself", false;
  }
  for (int v : loop)
    if (boundary_degree.count(v)) return why = "the loop touches the strip's boundary", false;
  for (const auto& [v, degree] : boundary_degree)
    if (degree != 2) return why = "a boundary of the strip touches itself", false;
  if (static_cast<int>(vertices.size()) - static_cast<int>(edges.size()) + static_cast<int>(out.faces.size()) != 0)
    return why = "the strip is not an annulus", false;
  std::vector<std::vector<int>> loops;
  std::unordered_set<int> visited;
  std::vector<int> starts;
  for (const auto& [v, w] : next) starts.push_back(v);
  std::sort(starts.begin(), starts.end());  // results independent of hash order
  for (int v0 : starts) {
    if (visited.count(v0)) continue;
    std::vector<int> cycle;
    for (int v = v0; visited.insert(v).second; v = next.at(v)) cycle.push_back(v);
    if (cycle.size() < 3) return why = "a boundary of the strip has fewer than three vertices", false;
    loops.push_back(std::move(cycle));
  }
  if (loops.size() != 2) return why = "the strip has " + std::to_string(loops.size()) + " boundaries, not two", false;
  out.boundaries = {loops[0], loops[1]};
  out.interior_vertices.clear();
  for (int v : vertices)
    if (!boundary_degree.count(v)) out.interior_vertices.push_back(v);
  std::sort(out.interior_vertices.begin(), out.interior_vertices.end());
  return true;
}

// Boundary smoothing by whole fans (see the header); returns the faces that changed side.
int smooth_boundary(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                    const SurfaceGraph& graph, const std::unordered_set<int>& on_loop, const FaceSet& near_loop,
                    const std::vector<char>& blocked, const StripOptions& options, FaceSet& strip) {
  int changed = 0;
  std::vector<int> around;
  for (int round = 0; round < options.smoothing_rounds; ++round) {
    int this_round = 0;
    std::vector<int> candidates;  // the strip's vertices, in a fixed order
    {
      std::unordered_set<int> seen;
      std::vector<int> faces(strip.begin(), strip.end());
      std::sort(faces.begin(), faces.end());
      for (int f : faces)
        for (int c = 0; c < 3; ++c)
          if (seen.insert(F(f, c)).second) candidates.push_back(F(f, c));
    }
    for (int v : candidates) {
      if (on_loop.count(v) || (!blocked.empty() && blocked[v])) continue;
      faces_around(graph, v, around);
      double inside = 0.0, outside = 0.0;
      bool any_in = false, any_out = false;
      for (int f : around) {
        const bool in = strip.count(f) > 0;
        (in ? inside : outside) += corner_angle(V, F, f, v);
        (in ? any_in : any_out) = true;
      }
      if (!any_in || !any_out) continue;
      const double total = inside + outside;
      bool add = outside < options.narrow_fan * total, give_back = inside < options.narrow_fan * total;
      for (int f : around) {
        const bool in = strip.count(f) > 0;
        if (give_back && in && near_loop.count(f)) give_back = false;
        for (int c = 0; c < 3 && add; ++c)
          if (!in && !blocked.empty() && blocked[F(f, c)]) add = false;
      }
      if (!add && !give_back) continue;
      for (int f : around) {
        if (add && strip.insert(f).second) ++this_round;
        if (!add && give_back && strip.erase(f)) ++this_round;
      }
    }
    changed += this_round;
    if (this_round == 0) break;
  }
  return changed;
}

}  // namespace

HandleStrip grow_handle_strip(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                              const SurfaceGraph& graph, const std::vector<int>& loop, const std::vector<char>& blocked,
                              const StripOptions& options, std::string* why) {
  HandleStrip strip;
  std::string reason = "the loop is empty";
  if (loop.size() < 3) {
    if (why) *why = reason;
    return strip;
  }
  const std::unordered_set<int> on_loop(loop.begin(), loop.end());
  FaceSet near_loop;  // faces with a loop vertex
  std::vector<int> around;
  for (int v : loop) {
    faces_around(graph, v, around);
    near_loop.insert(around.begin(), around.end());
  }
  const double steps = std::max(options.growth_steps, 0.0);
  double ring = 0.0;  // the growth distance per step: the farthest vertex of the loop's one-ring faces
  const std::unordered_map<int, double> distance = loop_distances(F, graph, loop, near_loop, steps, ring);
  const auto within = [&](int v, double radius) {
    const auto it = distance.find(v);
    return it != distance.end() && it->second <= radius;
  };

  // the faces within `radius` of the loop, through faces, from the loop's one-ring
  const auto grown = [&](double radius) {
    FaceSet in_strip(near_loop);
    std::vector<int> stack(near_loop.begin(), near_loop.end());
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int e : graph.face_edges[f]) {
        const int g = graph.other_face(e, f);
        if (g < 0 || in_strip.count(g)) continue;
        if (within(F(g, 0), radius) && within(F(g, 1), radius) && within(F(g, 2), radius)) {
          in_strip.insert(g);
          stack.push_back(g);
        }
      }
    }
    return in_strip;
  };

  for (int shrink = 0; shrink <= 5; ++shrink) {
    const double radius = shrink == 5 ? 0.0 : steps * ring * std::pow(0.5, shrink);
    const FaceSet base = grown(radius);
    FaceSet smoothed = base;
    const int changed = smooth_boundary(V, F, graph, on_loop, near_loop, blocked, options, smoothed);
    if (changed > 0 && check_annulus(F, graph, smoothed, loop, blocked, strip, reason)) {
      strip.growth_distance = radius;
      strip.smoothed_faces = changed;
      return strip;
    }
    if (check_annulus(F, graph, base, loop, blocked, strip, reason)) {
      strip.growth_distance = radius;
      return strip;
    }
  }
  strip = HandleStrip{};
  if (why) *why = reason;
  return strip;
}

}  // namespace genusmap
