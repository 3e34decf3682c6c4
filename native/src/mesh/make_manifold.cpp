#include "genusmap/mesh/make_manifold.h"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/union_find.h"

namespace genusmap {
namespace {

inline int next3(int i) { return i == 2 ? 0 : i + 1; }

// Vertex (or vertex class) at corner c of the faces F.
inline int corner_vertex(const Eigen::Ref<const RowMatrixX3i>& F, int c) { return F(c / 3, c % 3); }

// Glue the corners at both ends of glued face-edges x and y.
void unite_edge_corners(const Eigen::Ref<const RowMatrixX3i>& F, int x, int y, UnionFind& corners) {
  const int f = x / 3, i = x % 3, g = y / 3, j = y % 3;
  if (F(f, i) == F(g, j)) {  // both faces run the edge the same way
    corners.unite(3 * f + i, 3 * g + j);
    corners.unite(3 * f + next3(i), 3 * g + next3(j));
  } else {
    corners.unite(3 * f + i, 3 * g + next3(j));
    corners.unite(3 * f + next3(i), 3 * g + j);
  }
}

// Corner classes of the gluing `mate`, numbered by their first corner.
int corner_classes(const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& mate, std::vector<int>& class_of) {
  const int corner_count = static_cast<int>(mate.size());
  UnionFind corners(static_cast<size_t>(corner_count));
  for (int x = 0; x < corner_count; ++x)
    if (mate[x] > x) unite_edge_corners(F, x, mate[x], corners);
  class_of.assign(static_cast<size_t>(corner_count), -1);
  int count = 0;
  for (int c = 0; c < corner_count; ++c) {
    const int r = corners.find(c);
    if (class_of[r] < 0) class_of[r] = count++;
    class_of[c] = class_of[r];
  }
  return count;
}

// Runs of face-edges (ids) with the same undirected endpoints under `vertex_of_corner`; only face-edges for which
// `take` is true are considered. Calls visit(begin, end) per run of (key, face-edge id) pairs. The pairs are
// bucketed by their smaller endpoint (a counting sort, linear time) and each small bucket sorted by the other.
template <class Take, class Visit>
void for_each_edge_run(int corner_count, const std::vector<int>& vertex_of_corner, Take take, Visit visit) {
  int vertex_count = 0;
  for (int v : vertex_of_corner) vertex_count = std::max(vertex_count, v + 1);
  std::vector<int> bucket_start(static_cast<size_t>(vertex_count) + 1, 0);
  auto ends = [&](int x) {
    const int f = x / 3, i = x % 3;
    const int a = vertex_of_corner[3 * f + i], b = vertex_of_corner[3 * f + next3(i)];
    return std::pair<int, int>(std::min(a, b), std::max(a, b));
  };
  for (int x = 0; x < corner_count; ++x)
    if (take(x)) ++bucket_start[ends(x).first + 1];
  for (int v = 0; v < vertex_count; ++v) bucket_start[v + 1] += bucket_start[v];
  std::vector<std::pair<std::uint64_t, int>> keyed(static_cast<size_t>(bucket_start[vertex_count]));
  std::vector<int> fill(bucket_start.begin(), bucket_start.end() - 1);
  for (int x = 0; x < corner_count; ++x) {
    if (!take(x)) continue;
    const auto [lo, hi] = ends(x);
    keyed[fill[lo]++] = {(static_cast<std::uint64_t>(lo) << 32) | static_cast<std::uint32_t>(hi), x};
  }
  for (int v = 0; v < vertex_count; ++v)
    if (bucket_start[v + 1] - bucket_start[v] > 1)
      std::sort(keyed.begin() + bucket_start[v], keyed.begin() + bucket_start[v + 1]);
  for (size_t lo = 0; lo < keyed.size();) {
    size_t hi = lo + 1;
    while (hi < keyed.size() && keyed[hi].first == keyed[lo].first) ++hi;
    visit(keyed.data() + lo, keyed.data() + hi);
    lo = hi;
  }
}

void cut_loose(int f, std::vector<int>& mate) {
  for (int i = 0; i < 3; ++i) {
    const int x = 3 * f + i;
    if (mate[x] >= 0) mate[mate[x]] = -1;
    mate[x] = -1;
  }
}

// Makes the gluing `mate` a 2-manifold: loose face-edges (no mate) that join the same two vertex classes are glued
// in pairs when `may_glue`; faces on a set of loose copies that cannot be paired are cut loose from all neighbours.
// Repeats until the classes are stable. Marks cut faces in `loose`; returns how many faces were newly cut.
std::int64_t close_gluing(const Eigen::Ref<const RowMatrixX3i>& F, bool may_glue, std::vector<int>& mate,
                          std::vector<std::uint8_t>& loose, std::vector<int>& class_of) {
  const int corner_count = static_cast<int>(mate.size());
  std::int64_t cut = 0;
  for (int round = 0; round < 64; ++round) {
    corner_classes(F, mate, class_of);
    std::vector<int> to_cut;
    bool glued = false;
    for_each_edge_run(
        corner_count, class_of, [&](int x) { return mate[x] < 0; },
        [&](const std::pair<std::uint64_t, int>* b, const std::pair<std::uint64_t, int>* e) {
          if (e - b == 2 && may_glue) {
            mate[b[0].second] = b[1].second;
            mate[b[1].second] = b[0].second;
            glued = true;
          } else if (e - b >= 2) {
            for (auto* p = b; p != e; ++p) to_cut.push_back(p->second / 3);
          }
        });
    for (int f : to_cut) {
      if (!loose[f]) ++cut;
      loose[f] = 1;
      cut_loose(f, mate);
    }
    if (!glued && to_cut.empty()) break;
  }
  return cut;
}

// The first instance of a kind of repair, for its finding: an input face (or vertex) and a description.
struct FirstCase {
  std::int64_t index = -1;
  std::string text;
};

// 1. Glues face-edges that share an input edge with exactly one other face-edge; an edge with more is split (its
//    face-edges stay loose). Counts those edges in s.nonmanifold_edges. Returns the gluing: per face-edge its mate.
std::vector<int> glue_input_edges(const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& face_origin,
                                  ManifoldSurface& s, FirstCase& first) {
  const int corner_count = 3 * static_cast<int>(F.rows());
  std::vector<int> mate(static_cast<size_t>(corner_count), -1);
  std::vector<int> input_vertex(static_cast<size_t>(corner_count));
  for (int c = 0; c < corner_count; ++c) input_vertex[c] = corner_vertex(F, c);
  for_each_edge_run(
      corner_count, input_vertex, [](int) { return true; },
      [&](const std::pair<std::uint64_t, int>* b, const std::pair<std::uint64_t, int>* e) {
        if (e - b == 2) {
          mate[b[0].second] = b[1].second;
          mate[b[1].second] = b[0].second;
        } else if (e - b > 2 && s.nonmanifold_edges++ == 0) {
          const int x = b[0].second;
          first.index = face_origin[x / 3];
          std::ostringstream t;
          t << "edge (" << F(x / 3, x % 3) << ", " << F(x / 3, next3(x % 3)) << ") shared by " << (e - b) << " faces";
          first.text = t.str();
        }
      });
  return mate;
}

// 3. Components and orientation: a 0-1 breadth-first search (edges that keep the neighbour's input orientation
//    first), so flips are confined to faces that disagree with their surroundings; a component most of whose faces
//    came out reversed is reversed as a whole. Fills s.face_component and adds each component as orientable.
//    Returns per face +1 (kept) or -1 (flipped).
std::vector<signed char> orient_components(const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& mate,
                                           ManifoldSurface& s) {
  const int m = static_cast<int>(F.rows());
  std::vector<signed char> orient(static_cast<size_t>(m), 0);
  s.face_component = VectorXi::Constant(m, -1);
  std::deque<std::pair<int, signed char>> frontier;
  std::vector<int> members;
  for (int seed = 0; seed < m; ++seed) {
    if (s.face_component[seed] >= 0) continue;
    const int c = s.component_count();
    s.component_orientable.push_back(1);
    members.clear();
    frontier.push_back({seed, 1});
    while (!frontier.empty()) {
      const auto [f, o] = frontier.front();
      frontier.pop_front();
      if (s.face_component[f] >= 0) continue;
      s.face_component[f] = c;
      orient[f] = o;
      members.push_back(f);
      for (int i = 0; i < 3; ++i) {
        const int y = mate[3 * f + i];
        if (y < 0 || s.face_component[y / 3] >= 0) continue;
        const bool same_direction = F(f, i) == F(y / 3, y % 3);
        if (same_direction)
          frontier.push_back({y / 3, static_cast<signed char>(-o)});
        else
          frontier.push_front({y / 3, o});
      }
    }
    std::int64_t reversed = 0;
    for (int f : members) reversed += orient[f] < 0;
    if (2 * reversed > static_cast<std::int64_t>(members.size()))
      for (int f : members) orient[f] = static_cast<signed char>(-orient[f]);
  }
  return orient;
}

// 4. Orientation conflicts: glued pairs whose faces, as oriented, run the edge the same way. Marks their components
//    non-orientable and counts them in s.conflict_edges. Returns per face-edge 1 where it is on a conflict.
std::vector<std::uint8_t> find_conflicts(const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& face_origin,
                                         const std::vector<int>& mate, const std::vector<signed char>& orient,
                                         ManifoldSurface& s, FirstCase& first) {
  std::vector<std::uint8_t> conflict(mate.size(), 0);
  for (int x = 0; x < static_cast<int>(mate.size()); ++x) {
    const int y = mate[x];
    if (y < x) continue;
    const int f = x / 3, g = y / 3;
    const bool same_direction = F(f, x % 3) == F(g, y % 3);
    if (same_direction == (orient[f] == orient[g])) {
      conflict[x] = conflict[y] = 1;
      s.component_orientable[s.face_component[f]] = 0;
      if (s.conflict_edges++ == 0) {
        first.index = face_origin[f];
        std::ostringstream t;
        t << "edge (" << F(f, x % 3) << ", " << F(f, next3(x % 3)) << ") of face " << face_origin[f];
        first.text = t.str();
      }
    }
  }
  return conflict;
}

// The vertices of the half-edge mesh: per corner its vertex class, and the faces cut loose there only.
struct HalfedgeVertices {
  std::vector<int> corner_class;
  std::int64_t loose_faces = 0;
};

// 5. The half-edge mesh: the surface cut along conflicts. Where that leaves loose face-edges on the same two
//    vertices, those faces are cut loose in the half-edge mesh only (the topology keeps the true surface). Sets
//    s.halfedge_edges.
HalfedgeVertices halfedge_vertices(const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& mate,
                                   const std::vector<std::uint8_t>& conflict, const std::vector<int>& surface_class,
                                   ManifoldSurface& s) {
  const int corner_count = static_cast<int>(mate.size());
  std::vector<int> build_mate = mate;
  HalfedgeVertices h;
  h.corner_class = surface_class;  // the same when nothing is cut
  if (s.conflict_edges > 0) {
    for (int x = 0; x < corner_count; ++x)
      if (conflict[x]) build_mate[x] = -1;
    std::vector<std::uint8_t> build_loose(static_cast<size_t>(F.rows()), 0);
    h.loose_faces = close_gluing(F, false, build_mate, build_loose, h.corner_class);
  }
  std::int64_t build_glued_pairs = 0;
  for (int x = 0; x < corner_count; ++x) build_glued_pairs += build_mate[x] > x;
  s.halfedge_edges = corner_count - build_glued_pairs;
  return h;
}

inline int class_count(const std::vector<int>& corner_class) {
  return corner_class.empty() ? 0 : *std::max_element(corner_class.begin(), corner_class.end()) + 1;
}

// 6. The outputs: the gluing, the vertices of both meshes, and the oriented faces over the half-edge mesh's vertices.
//    Returns the input face of the first flipped face (-1 if none).
std::int64_t write_surface(const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& face_origin,
                           const std::vector<int>& mate, const std::vector<int>& surface_class,
                           const std::vector<int>& build_class, const std::vector<signed char>& orient,
                           ManifoldSurface& s) {
  const int m = static_cast<int>(F.rows());
  s.mate = Eigen::Map<const RowMatrixX3i>(mate.data(), m, 3);
  s.vertex_origin.resize(class_count(build_class));
  s.surface_vertex_origin.resize(class_count(surface_class));
  s.surface_corner_vertex.resize(m, 3);
  for (int c = 0; c < 3 * m; ++c) {
    const int v = corner_vertex(F, c);
    s.vertex_origin[build_class[c]] = v;
    s.surface_vertex_origin[surface_class[c]] = v;
    s.surface_corner_vertex(c / 3, c % 3) = surface_class[c];
  }
  s.faces.resize(m, 3);
  s.face_flipped.resize(m);
  std::int64_t flip_example = -1;
  for (int f = 0; f < m; ++f) {
    const bool flip = orient[f] < 0;
    s.face_flipped[f] = flip;
    s.faces(f, 0) = build_class[3 * f];
    s.faces(f, 1) = build_class[3 * f + (flip ? 2 : 1)];
    s.faces(f, 2) = build_class[3 * f + (flip ? 1 : 2)];
    if (flip && s.flipped_faces++ == 0) flip_example = face_origin[f];
  }
  return flip_example;
}

// Counts in s.nonmanifold_vertices the input vertices the true surface splits into several fans; the repair for them.
void report_split_vertices(const Eigen::Ref<const RowMatrixX3i>& F, ManifoldSurface& s, Findings& findings) {
  const int max_vertex = F.maxCoeff();
  std::vector<int> fans_per_vertex(static_cast<size_t>(max_vertex + 1), 0);
  for (int u = 0; u < s.surface_vertex_count(); ++u) ++fans_per_vertex[s.surface_vertex_origin[u]];
  std::int64_t example = -1, added = 0;
  for (int v = 0; v <= max_vertex; ++v) {
    if (fans_per_vertex[v] <= 1) continue;
    added += fans_per_vertex[v] - 1;
    if (s.nonmanifold_vertices++ == 0) example = v;
  }
  if (s.nonmanifold_vertices > 0)
    findings.repairs.push_back({"nonmanifold_vertex", s.nonmanifold_vertices, example,
                                "split " + std::to_string(s.nonmanifold_vertices) +
                                    " non-manifold vertex/vertices (their faces form several fans) into one vertex "
                                    "per fan, adding " +
                                    std::to_string(added) + " vertices; first: vertex " + std::to_string(example)});
}

}  // namespace

ManifoldSurface make_manifold(const Eigen::Ref<const RowMatrixX3i>& F, const VectorXi& face_origin,
                              Findings& findings) {
  const int m = static_cast<int>(F.rows());
  ManifoldSurface s;
  s.face_origin = face_origin;
  FirstCase first_nonmanifold, first_conflict;
  std::vector<int> mate = glue_input_edges(F, face_origin, s, first_nonmanifold);
  // 2. The true surface: splitting vertices into fans can leave two loose face-edges on the same two vertices.
  std::vector<int> surface_class;
  std::vector<std::uint8_t> isolated(static_cast<size_t>(m), 0);
  s.isolated_faces = close_gluing(F, true, mate, isolated, surface_class);
  const std::vector<signed char> orient = orient_components(F, mate, s);
  const std::vector<std::uint8_t> conflict = find_conflicts(F, face_origin, mate, orient, s, first_conflict);
  const HalfedgeVertices halfedge = halfedge_vertices(F, mate, conflict, surface_class, s);
  const std::int64_t first_flip = write_surface(F, face_origin, mate, surface_class, halfedge.corner_class, orient, s);

  // 7. Findings, in the order the repairs happened.
  if (s.nonmanifold_edges > 0)
    findings.repairs.push_back(
        {"nonmanifold_edge", s.nonmanifold_edges, first_nonmanifold.index,
         "split " + std::to_string(s.nonmanifold_edges) +
             " non-manifold edge(s) so that each of their faces has its own copy; first: " + first_nonmanifold.text});
  report_split_vertices(F, s, findings);
  if (s.isolated_faces > 0) {
    std::int64_t example = -1;
    for (int f = 0; f < m && example < 0; ++f)
      if (isolated[f]) example = face_origin[f];
    findings.repairs.push_back({"isolated_face", s.isolated_faces, example,
                                "cut " + std::to_string(s.isolated_faces) +
                                    " face(s) loose from their neighbours where an edge stayed non-manifold after "
                                    "splitting; first: face " +
                                    std::to_string(example)});
  }
  if (s.flipped_faces > 0)
    findings.repairs.push_back({"flipped_face", s.flipped_faces, first_flip,
                                "flipped " + std::to_string(s.flipped_faces) +
                                    " face(s) so that each component is oriented consistently; first: face " +
                                    std::to_string(first_flip)});
  if (s.conflict_edges > 0) {
    const auto non_orientable =
        std::count(s.component_orientable.begin(), s.component_orientable.end(), std::uint8_t{0});
    findings.warnings.push_back(
        {"non_orientable", static_cast<std::int64_t>(non_orientable), first_conflict.index,
         std::to_string(non_orientable) +
             " component(s) are non-orientable (each contains a Moebius strip): " + std::to_string(s.conflict_edges) +
             " edge(s) cannot be oriented consistently; first: " + first_conflict.text +
             (halfedge.loose_faces > 0 ? " (" + std::to_string(halfedge.loose_faces) + " face(s) kept apart)" : "") +
             ". A non-orientable surface has no genus: it is counted in crosscaps. Cut Handles skips such components, "
             "Unwrap cuts them open along the edges where the orientation clashes."});
  }
  return s;
}

}  // namespace genusmap
