#include "genusmap/geometry/degenerate_faces.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>

namespace genusmap {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Kernel::Point_3 point(const Eigen::Ref<const RowMatrixX3d>& V, int v) { return {V(v, 0), V(v, 1), V(v, 2)}; }

bool collinear(const Eigen::Ref<const RowMatrixX3d>& V, int a, int b, int c) {
  return CGAL::collinear(point(V, a), point(V, b), point(V, c));
}

std::uint64_t directed(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// The corner of face f lying strictly between the other two in a frame where the face is collinear; -1 if the face
// is degenerate with no such corner (two corners equal) or not degenerate at all.
int middle_corner(const std::vector<RowMatrixX3d>& positions, const RowMatrixX3i& F, int f, bool& degenerate) {
  degenerate = false;
  for (const RowMatrixX3d& V : positions) {
    if (!collinear(V, F(f, 0), F(f, 1), F(f, 2))) continue;
    degenerate = true;
    for (int k = 0; k < 3; ++k)
      if (CGAL::collinear_are_strictly_ordered_along_line(point(V, F(f, (k + 1) % 3)), point(V, F(f, k)),
                                                          point(V, F(f, (k + 2) % 3))))
        return k;
  }
  return -1;
}

}  // namespace

int first_degenerate_face(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (collinear(V, F(f, 0), F(f, 1), F(f, 2))) return static_cast<int>(f);
  return -1;
}

DegenerateFlips flip_degenerate_faces(const std::vector<RowMatrixX3d>& positions, RowMatrixX3i& F,
                                      std::vector<int>* origin) {
  DegenerateFlips out;
  std::unordered_map<std::uint64_t, int> face_of;  // directed edge -> the face running it
  std::unordered_set<std::uint64_t> edges;         // undirected, as (min, max)
  const auto add = [&](int f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      face_of[directed(a, b)] = f;
      edges.insert(directed(std::min(a, b), std::max(a, b)));
    }
  };
  const auto remove = [&](int f) {
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      face_of.erase(directed(a, b));
      edges.erase(directed(std::min(a, b), std::max(a, b)));
    }
  };
  bool any = false;
  for (const RowMatrixX3d& V : positions) any = any || first_degenerate_face(V, F) >= 0;
  if (!any) return out;
  for (Eigen::Index f = 0; f < F.rows(); ++f) add(static_cast<int>(f));
  // each flip leaves two proper triangles unless the neighbour's apex is collinear too; a bound keeps chains of
  // slivers from flipping back and forth
  const Eigen::Index limit = 4 * F.rows() + 16;
  std::vector<int> queue;
  for (Eigen::Index f = 0; f < F.rows(); ++f) queue.push_back(static_cast<int>(f));
  for (Eigen::Index step = 0; !queue.empty() && step < limit; ++step) {
    const int f = queue.back();
    queue.pop_back();
    bool degenerate = false;
    const int k = middle_corner(positions, F, f, degenerate);
    if (!degenerate) continue;
    // face (a, b, c) with c between a and b; its neighbour (b, a, d) across a -> b
    const int c = k < 0 ? -1 : F(f, k), a = k < 0 ? -1 : F(f, (k + 1) % 3), b = k < 0 ? -1 : F(f, (k + 2) % 3);
    const auto across = k < 0 ? face_of.end() : face_of.find(directed(b, a));
    int g = -1, d = -1;
    if (across != face_of.end()) {
      g = across->second;
      for (int j = 0; j < 3; ++j)
        if (F(g, j) != a && F(g, j) != b) d = F(g, j);
    }
    if (g < 0 || d < 0 || d == c || edges.count(directed(std::min(c, d), std::max(c, d)))) continue;
    remove(f);
    remove(g);
    F.row(f) << a, d, c;
    F.row(g) << d, b, c;
    add(f);
    add(g);
    if (out.first < 0) out.first = origin ? (*origin)[f] : f;
    if (origin) (*origin)[f] = (*origin)[g];  // both triangles lie in g's
    ++out.flips;
    // the two new faces, and their neighbours: a flip there may have been blocked by the edge just removed
    for (const int h : {f, g}) {
      queue.push_back(h);
      for (int j = 0; j < 3; ++j) {
        const auto next = face_of.find(directed(F(h, (j + 1) % 3), F(h, j)));
        if (next != face_of.end()) queue.push_back(next->second);
      }
    }
  }
  for (const RowMatrixX3d& V : positions) {
    const int f = first_degenerate_face(V, F);
    if (f >= 0) {
      out.unresolved = origin ? (*origin)[f] : f;
      break;
    }
  }
  return out;
}

}  // namespace genusmap
