#include "genusmap/geometry/degenerate_faces.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cstdint>
#include <unordered_map>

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

// The corner of face f lying strictly between the other two, in the first frame where its corners are collinear; -1
// if they are collinear in none, or only with two corners equal (which no flip mends).
int middle_corner(const std::vector<RowMatrixX3d>& positions, const RowMatrixX3i& F, int f) {
  for (const RowMatrixX3d& V : positions) {
    if (!collinear(V, F(f, 0), F(f, 1), F(f, 2))) continue;
    for (int k = 0; k < 3; ++k)
      if (CGAL::collinear_are_strictly_ordered_along_line(point(V, F(f, (k + 1) % 3)), point(V, F(f, k)),
                                                          point(V, F(f, (k + 2) % 3))))
        return k;
    return -1;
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
  bool any = false;
  for (const RowMatrixX3d& V : positions) any = any || first_degenerate_face(V, F) >= 0;
  if (!any) return out;
  std::unordered_map<std::uint64_t, int> face_of;  // directed edge -> the face running it
  const auto add = [&](int f) {
    for (int k = 0; k < 3; ++k) face_of[directed(F(f, k), F(f, (k + 1) % 3))] = f;
  };
  const auto remove = [&](int f) {
    for (int k = 0; k < 3; ++k) face_of.erase(directed(F(f, k), F(f, (k + 1) % 3)));
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) add(static_cast<int>(f));
  // each flip leaves two proper triangles unless the neighbour's apex is collinear too; a bound keeps chains of
  // slivers from flipping back and forth
  const Eigen::Index limit = 4 * F.rows() + 16;
  std::vector<int> queue;
  for (Eigen::Index f = 0; f < F.rows(); ++f) queue.push_back(static_cast<int>(f));
  for (Eigen::Index step = 0; !queue.empty() && step < limit; ++step) {
    const int f = queue.back();
    queue.pop_back();
    const int k = middle_corner(positions, F, f);
    if (k < 0) continue;
    // face (a, b, c) with c between a and b; its neighbour (b, a, d) across a -> b
    const int c = F(f, k), a = F(f, (k + 1) % 3), b = F(f, (k + 2) % 3);
    const auto across = face_of.find(directed(b, a));
    if (across == face_of.end()) continue;  // a border
    const int g = across->second;
    const int d = F(g, 0) + F(g, 1) + F(g, 2) - a - b;
    // the new edge c-d must not exist already (the flip would duplicate it)
    if (d == c || face_of.count(directed(c, d)) || face_of.count(directed(d, c))) continue;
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
      out.unresolved = f;
      break;
    }
  }
  return out;
}

}  // namespace genusmap
