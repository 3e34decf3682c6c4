#include "genusmap/sphere/handle_strip.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "genusmap/geometry/shortest_paths.h"

namespace genusmap {

namespace {

struct VertexFaces {
  std::vector<int> start, face;  // CSR: faces around each vertex
};

VertexFaces vertex_faces(const Eigen::Ref<const RowMatrixX3i>& F, int vertex_count) {
  VertexFaces vf;
  vf.start.assign(static_cast<size_t>(vertex_count) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) ++vf.start[F(f, c) + 1];
  for (int v = 0; v < vertex_count; ++v) vf.start[v + 1] += vf.start[v];
  vf.face.resize(static_cast<size_t>(vf.start.back()));
  std::vector<int> fill(vf.start.begin(), vf.start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) vf.face[fill[F(f, c)]++] = static_cast<int>(f);
  return vf;
}

double corner_angle(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, int f, int v) {
  int c = 0;
  while (F(f, c) != v) ++c;
  const Eigen::RowVector3d a = V.row(F(f, (c + 1) % 3)) - V.row(v), b = V.row(F(f, (c + 2) % 3)) - V.row(v);
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The strip `in_strip` (per face) as an annulus: connected, Euler characteristic 0, two simple boundary loops, no
// blocked vertex, the loop's vertices inside. Returns false with the reason otherwise; fills the boundaries.
bool check_annulus(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                   const std::vector<char>& in_strip, const std::vector<int>& loop, const std::vector<char>& blocked,
                   HandleStrip& strip, std::string& why) {
  strip.faces.clear();
  for (int f = 0; f < graph.face_count; ++f)
    if (in_strip[f]) strip.faces.push_back(f);
  if (strip.faces.empty()) return why = "the strip is empty", false;
  // connected
  std::vector<char> seen(static_cast<size_t>(graph.face_count), 0);
  std::vector<int> stack{strip.faces.front()};
  seen[strip.faces.front()] = 1;
  size_t reached = 0;
  while (!stack.empty()) {
    const int f = stack.back();
    stack.pop_back();
    ++reached;
    for (int e : graph.face_edges[f]) {
      const int g = graph.other_face(e, f);
      if (g >= 0 && in_strip[g] && !seen[g]) seen[g] = 1, stack.push_back(g);
    }
  }
  if (reached != strip.faces.size()) return why = "the strip falls apart", false;
  // vertices, edges, boundary edges
  std::vector<char> used(static_cast<size_t>(graph.vertex_count), 0);
  int vertices = 0, edges = 0;
  for (int f : strip.faces)
    for (int c = 0; c < 3; ++c) {
      const int v = F(f, c);
      if (!used[v]) used[v] = 1, ++vertices;
      if (!blocked.empty() && blocked[v]) return why = "the strip reaches another handle's strip or cap", false;
    }
  std::unordered_map<int, int> next;  // boundary vertex -> the next one, as the remaining face runs the edge
  std::vector<int> boundary_degree(static_cast<size_t>(graph.vertex_count), 0);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const int f0 = graph.edge_faces[e][0], f1 = graph.edge_faces[e][1];
    const bool s0 = f0 >= 0 && in_strip[f0], s1 = f1 >= 0 && in_strip[f1];
    if (!s0 && !s1) continue;
    ++edges;
    if (s0 && s1) continue;
    if (f0 < 0 || f1 < 0) return why = "the strip reaches a boundary of the surface", false;
    // edge_faces[e][0] runs a -> b: if it stays, the hole runs a -> b
    const int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    const int from = s0 ? b : a, to = s0 ? a : b;
    ++boundary_degree[a], ++boundary_degree[b];
    if (!next.emplace(from, to).second) return why = "a boundary of the strip touches itself", false;
  }
  for (int v : loop)
    if (boundary_degree[v] > 0) return why = "the loop touches the strip's boundary", false;
  for (const auto& [v, w] : next)
    if (boundary_degree[v] != 2) return why = "a boundary of the strip touches itself", false;
  if (vertices - edges + static_cast<int>(strip.faces.size()) != 0) return why = "the strip is not an annulus", false;
  std::vector<std::vector<int>> loops;
  std::unordered_map<int, char> visited;
  for (const auto& [v0, w0] : next) {
    if (visited.count(v0)) continue;
    std::vector<int> cycle;
    for (int v = v0; !visited.count(v); v = next.at(v)) {
      visited[v] = 1;
      cycle.push_back(v);
    }
    if (cycle.size() < 3) return why = "a boundary of the strip has fewer than three vertices", false;
    loops.push_back(std::move(cycle));
  }
  if (loops.size() != 2) return why = "the strip has " + std::to_string(loops.size()) + " boundaries, not two", false;
  // canonical start (smallest vertex) so that results do not depend on hash order
  for (auto& cycle : loops) std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
  if (loops[1].front() < loops[0].front()) std::swap(loops[0], loops[1]);
  strip.boundaries = {loops[0], loops[1]};
  strip.interior_vertices.clear();
  for (int v = 0; v < graph.vertex_count; ++v) {
    if (!used[v] || boundary_degree[v] > 0) continue;
    strip.interior_vertices.push_back(v);
  }
  return true;
}

// Boundary smoothing by whole fans (see the header); returns the faces that changed side.
int smooth_boundary(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                    const VertexFaces& vf, const std::vector<char>& on_loop, const std::vector<char>& near_loop,
                    const std::vector<char>& blocked, const StripOptions& options, std::vector<char>& in_strip) {
  int changed = 0;
  for (int round = 0; round < options.smoothing_rounds; ++round) {
    int this_round = 0;
    for (int v = 0; v < static_cast<int>(vf.start.size()) - 1; ++v) {
      if (on_loop[v] || (!blocked.empty() && blocked[v])) continue;
      double inside = 0.0, outside = 0.0;
      bool any_in = false, any_out = false;
      for (int j = vf.start[v]; j < vf.start[v + 1]; ++j) {
        const int f = vf.face[j];
        const double angle = corner_angle(V, F, f, v);
        (in_strip[f] ? inside : outside) += angle;
        (in_strip[f] ? any_in : any_out) = true;
      }
      if (!any_in || !any_out) continue;
      const double total = inside + outside;
      bool add = outside < options.narrow_fan * total, give_back = inside < options.narrow_fan * total;
      for (int j = vf.start[v]; j < vf.start[v + 1] && (add || give_back); ++j) {
        const int f = vf.face[j];
        for (int c = 0; c < 3; ++c) {
          const int u = F(f, c);
          if (add && !in_strip[f] && !blocked.empty() && blocked[u]) add = false;
          if (give_back && in_strip[f] && near_loop[f]) give_back = false;
        }
      }
      if (!add && !give_back) continue;
      for (int j = vf.start[v]; j < vf.start[v + 1]; ++j) {
        const int f = vf.face[j];
        if (add && !in_strip[f]) in_strip[f] = 1, ++this_round;
        if (!add && give_back && in_strip[f]) in_strip[f] = 0, ++this_round;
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
  const VertexFaces vf = vertex_faces(F, graph.vertex_count);
  std::vector<char> on_loop(static_cast<size_t>(graph.vertex_count), 0);
  for (int v : loop) on_loop[v] = 1;
  std::vector<char> near_loop(static_cast<size_t>(graph.face_count), 0);  // faces with a loop vertex
  for (int v : loop)
    for (int j = vf.start[v]; j < vf.start[v + 1]; ++j) near_loop[vf.face[j]] = 1;
  const ShortestPaths paths = shortest_paths(graph, loop);
  double ring = 0.0;  // the growth distance per step: the farthest vertex of the loop's one-ring faces
  for (int f = 0; f < graph.face_count; ++f)
    if (near_loop[f])
      for (int c = 0; c < 3; ++c) ring = std::max(ring, paths.distance[F(f, c)]);

  // the faces within `radius` of the loop, through faces, from the loop's one-ring
  const auto grown = [&](double radius) {
    std::vector<char> in_strip(near_loop);
    std::vector<int> stack;
    for (int f = 0; f < graph.face_count; ++f)
      if (near_loop[f]) stack.push_back(f);
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int e : graph.face_edges[f]) {
        const int g = graph.other_face(e, f);
        if (g < 0 || in_strip[g]) continue;
        bool inside = true;
        for (int c = 0; c < 3 && inside; ++c) inside = paths.distance[F(g, c)] <= radius;
        if (inside) in_strip[g] = 1, stack.push_back(g);
      }
    }
    return in_strip;
  };

  const double steps = std::max(options.growth_steps, 0.0);
  for (int shrink = 0; shrink <= 5; ++shrink) {
    const double radius = shrink == 5 ? 0.0 : steps * ring * std::pow(0.5, shrink);
    const std::vector<char> base = grown(radius);
    std::vector<char> smoothed = base;
    const int changed = smooth_boundary(V, F, vf, on_loop, near_loop, blocked, options, smoothed);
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
