#include "kept_hole_seams.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>

#include "common/union_find.h"
#include "genusmap/cut/cut_open.h"

namespace genusmap::uv_internal {

namespace {

constexpr size_t kSingleChecks = 16;  // moves checked one by one when together they do not keep every chart a disk

// A region's seam path (the part of it that moves) and rim arc (edges of the working graph).
struct Move {
  std::vector<int> seam_path, rim_arc;
};

// The ends of a set of edges if they can be one simple open path (two ends, every other vertex on two of the edges;
// a path and a separate cycle pass too, which `ordered` tells).
bool path_ends(const SurfaceGraph& graph, const std::vector<int>& edges, std::map<int, int>& degree, int ends[2]) {
  degree.clear();
  for (int e : edges)
    for (int v : graph.edge_vertices[e]) ++degree[v];
  int found = 0;
  for (const auto& [v, d] : degree) {
    if (d > 2) return false;
    if (d == 1) {
      if (found == 2) return false;
      ends[found++] = v;
    }
  }
  return found == 2 && degree.size() == edges.size() + 1;
}

// Whether a seam edge other than those in `own` meets vertex v.
bool other_seam_at(const SurfaceGraph& graph, int v, const std::vector<char>& seam, const std::vector<char>& own) {
  for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
    const int e = graph.vertex_edges[j];
    if (seam[e] && !own[e]) return true;
  }
  return false;
}

// The edges of a path in order from its end `from`, as far as they join up (all of them for one simple open path).
std::vector<int> ordered(const SurfaceGraph& graph, const std::vector<int>& edges, int from) {
  std::map<int, std::vector<int>> at;  // per vertex: its path edges
  for (int e : edges)
    for (int v : graph.edge_vertices[e]) at[v].push_back(e);
  std::vector<int> out;
  int v = from, previous = -1;
  while (out.size() < edges.size()) {
    const std::vector<int>& here = at[v];
    int e = -1;
    for (int candidate : here)
      if (candidate != previous) e = candidate;
    if (e < 0) break;
    out.push_back(e);
    v = graph.other_vertex(e, v);
    previous = e;
  }
  return out;
}

// Narrows a move whose seam path is one simple path and whose rim arc is one arc with the same ends, with no other
// seam meeting the arc between its ends: where other seams meet the seam path, it keeps its part from one end to the
// farthest of them (the cut stays connected through it) and only the rest moves onto the arc, from the end that
// leaves the shorter part. False, with the move unchanged, if the region's boundary is not of that shape.
bool narrow_to_one_path(const SurfaceGraph& graph, const std::vector<char>& seam, Move& move) {
  std::map<int, int> seam_degree, rim_degree;
  int seam_ends[2], rim_ends[2];
  if (!path_ends(graph, move.seam_path, seam_degree, seam_ends) ||
      !path_ends(graph, move.rim_arc, rim_degree, rim_ends))
    return false;
  if (std::minmax(seam_ends[0], seam_ends[1]) != std::minmax(rim_ends[0], rim_ends[1])) return false;
  std::vector<char> own(seam.size(), 0);
  for (int e : move.seam_path) own[e] = 1;
  for (int e : move.rim_arc) own[e] = 1;
  for (const auto& [v, d] : rim_degree)
    if (d == 2 && other_seam_at(graph, v, seam, own)) return false;
  const std::vector<int> path = ordered(graph, move.seam_path, seam_ends[0]);
  if (path.size() != move.seam_path.size()) return false;
  size_t first = path.size(), last = 0;  // the path's vertices met by other seams, as edges before them
  int v = seam_ends[0];
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    v = graph.other_vertex(path[i], v);
    if (!other_seam_at(graph, v, seam, own)) continue;
    first = std::min(first, i + 1);
    last = i + 1;
  }
  if (first == path.size())
    move.seam_path = path;
  else if (path.size() - last >= first)
    move.seam_path.assign(path.begin() + static_cast<std::ptrdiff_t>(last), path.end());
  else
    move.seam_path.assign(path.begin(), path.begin() + static_cast<std::ptrdiff_t>(first));
  return true;
}

// The move for a region (its faces flagged in `in_region`), a disk (Euler characteristic 1) with no seam inside it,
// off the mesh's own open boundary, bounded by seams and arcs of kept holes' rims. Bounded by one seam path and one
// arc of one rim, only that path moves (narrow_to_one_path). Otherwise its whole boundary swaps: every seam edge of
// it leaves the cut and every rim edge of it changes sides, e.g. two chords that cross the gap of one hole with a rim
// edge on each side. The cut then changes by the boundary of a disk only; the caller checks that the charts stay
// disks. False if the region is not such a disk.
bool plan_move(const RowMatrixX3i& F, const SurfaceGraph& graph, int real_faces, const std::vector<char>& seam,
               const std::vector<int>& faces, const std::vector<char>& in_region, Move& move) {
  int apex = -1;
  bool one_hole = true;
  std::map<int, int> vertex_seen;
  int edges = 0;
  for (int f : faces) {
    for (int k = 0; k < 3; ++k) {
      vertex_seen[F(f, k)] = 1;
      const int e = graph.face_edges[f][k];
      const int o = graph.other_face(e, f);
      if (o < 0) return false;  // on the mesh's own open boundary
      if (in_region[o]) {
        if (seam[e]) return false;
        edges += o > f;  // an inner edge, counted from one of its faces
        continue;
      }
      ++edges;
      if (o < real_faces) {  // another island, so across a seam
        move.seam_path.push_back(e);
        continue;
      }
      int tip = -1;  // the cone face's vertex off the edge: its apex
      for (int c = 0; c < 3; ++c)
        if (F(o, c) != graph.edge_vertices[e][0] && F(o, c) != graph.edge_vertices[e][1]) tip = F(o, c);
      one_hole = one_hole && (apex < 0 || tip == apex);
      apex = tip;
      move.rim_arc.push_back(e);
    }
  }
  if (move.seam_path.empty() || move.rim_arc.empty()) return false;
  const std::int64_t chi =
      static_cast<std::int64_t>(vertex_seen.size()) - edges + static_cast<std::int64_t>(faces.size());
  if (chi != 1) return false;
  if (one_hole) narrow_to_one_path(graph, seam, move);
  return true;
}

// The seam from the region's seam path onto its rim arc: the seam path leaves the cut, the rim arc changes sides (a rim
// edge the cut already ran along leaves it, as the sum of the cut and the region's boundary does).
void apply(const Move& move, std::vector<char>& seam, std::vector<char>& added) {
  for (int e : move.seam_path) seam[e] = added[e] = 0;
  for (int e : move.rim_arc) seam[e] = added[e] = !seam[e];
}

// The regions the seams cut off from the largest island of their surface component: real faces joined across edges
// that are not seams, apart from the largest such set of each component (joined across every edge).
std::vector<std::vector<int>> cut_off_regions(const SurfaceGraph& graph, int real_faces,
                                              const std::vector<char>& seam) {
  UnionFind island(static_cast<size_t>(real_faces)), component(static_cast<size_t>(graph.face_count));
  for (int e = 0; e < graph.edge_count(); ++e) {
    const int f = graph.edge_faces[e][0], g = graph.edge_faces[e][1];
    if (f < 0 || g < 0) continue;
    component.unite(f, g);
    if (!seam[e] && f < real_faces && g < real_faces) island.unite(f, g);
  }
  std::map<int, std::vector<int>> members;  // by island root
  for (int f = 0; f < real_faces; ++f) members[island.find(f)].push_back(f);
  std::map<int, int> largest;  // per component root: the island root with the most faces (the first of equals)
  for (const auto& [root, faces] : members) {
    const int c = component.find(root);
    auto it = largest.find(c);
    if (it == largest.end() || members[it->second].size() < faces.size()) largest[c] = root;
  }
  std::vector<std::vector<int>> out;
  for (auto& [root, faces] : members)
    if (largest[component.find(root)] != root) out.push_back(std::move(faces));
  return out;
}

}  // namespace

int reroute_seams_along_kept_holes(const RowMatrixX3i& F, const SurfaceGraph& graph, int real_faces,
                                   std::vector<char>& seam, std::vector<char>& added) {
  if (real_faces >= graph.face_count) return 0;  // no hole kept
  std::vector<Move> moves;
  std::vector<char> in_region(static_cast<size_t>(graph.face_count), 0);
  for (const std::vector<int>& faces : cut_off_regions(graph, real_faces, seam)) {
    for (int f : faces) in_region[f] = 1;
    Move move;
    if (plan_move(F, graph, real_faces, seam, faces, in_region, move)) moves.push_back(std::move(move));
    for (int f : faces) in_region[f] = 0;
  }
  if (moves.empty()) return 0;
  const int charts = cut_disk_count(F, graph, seam);
  if (charts < 0) return 0;
  const std::vector<char> seam_before = seam, added_before = added;
  for (const Move& m : moves) apply(m, seam, added);
  if (cut_disk_count(F, graph, seam) == charts) return static_cast<int>(moves.size());
  // some move does not keep the charts disks: each on its own (the first few: each check counts the whole cut)
  seam = seam_before;
  added = added_before;
  int kept = 0;
  if (moves.size() > kSingleChecks) moves.resize(kSingleChecks);
  for (const Move& m : moves) {
    const std::vector<char> seam_now = seam, added_now = added;
    apply(m, seam, added);
    if (cut_disk_count(F, graph, seam) == charts) {
      ++kept;
    } else {
      seam = seam_now;
      added = added_now;
    }
  }
  return kept;
}

}  // namespace genusmap::uv_internal
