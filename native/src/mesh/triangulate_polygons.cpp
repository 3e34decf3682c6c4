#include "genusmap/mesh/triangulate_polygons.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <unordered_set>

namespace genusmap {
namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

}  // namespace

Triangulation triangulate_polygons(const Eigen::Ref<const VectorXi>& loop_vertices,
                                   const Eigen::Ref<const VectorXi>& polygon_sizes) {
  std::int64_t total = 0, triangles = 0;
  bool has_polygons = false;
  for (Eigen::Index p = 0; p < polygon_sizes.size(); ++p) {
    const int k = polygon_sizes[p];
    if (k < 0) throw std::invalid_argument("polygon " + std::to_string(p) + " has a negative size");
    total += k;
    if (k >= 3) triangles += k - 2;
    has_polygons = has_polygons || k > 3;
  }
  if (total != loop_vertices.size()) {
    std::ostringstream s;
    s << "polygon sizes add up to " << total << " corners but " << loop_vertices.size() << " vertex indices were given";
    throw std::invalid_argument(s.str());
  }

  // A fan diagonal that is also an edge of the mesh (or another polygon's diagonal) would make a non-manifold edge
  // the user's mesh does not have, so each polygon's fan starts at the first corner whose diagonals are all new.
  std::unordered_set<std::uint64_t> edges;
  if (has_polygons) {
    edges.reserve(static_cast<size_t>(2 * total));
    Eigen::Index start = 0;
    for (Eigen::Index p = 0; p < polygon_sizes.size(); ++p) {
      const int k = polygon_sizes[p];
      for (int i = 0; i < k && k >= 2; ++i)
        edges.insert(edge_key(loop_vertices[start + i], loop_vertices[start + (i + 1) % k]));
      start += k;
    }
  }

  Triangulation t;
  t.faces.resize(triangles, 3);
  t.tri_polygon.resize(triangles);
  Eigen::Index start = 0, row = 0;
  for (Eigen::Index p = 0; p < polygon_sizes.size(); ++p) {
    const int k = polygon_sizes[p];
    if (k < 3 && t.skipped++ == 0) t.first_skipped = p;
    int apex = 0;
    if (k > 3) {
      auto corner = [&](int i) { return loop_vertices[start + (i % k)]; };
      for (int a = 0; a < k; ++a) {
        bool fresh = true;
        for (int i = 2; i <= k - 2 && fresh; ++i) fresh = edges.count(edge_key(corner(a), corner(a + i))) == 0;
        if (fresh) {
          apex = a;
          break;
        }
      }
      for (int i = 2; i <= k - 2; ++i) edges.insert(edge_key(corner(apex), corner(apex + i)));
    }
    for (int i = 1; i + 1 < k; ++i, ++row) {
      t.faces.row(row) << loop_vertices[start + apex], loop_vertices[start + (apex + i) % k],
          loop_vertices[start + (apex + i + 1) % k];
      t.tri_polygon[row] = static_cast<int>(p);
    }
    start += k;
  }
  return t;
}

}  // namespace genusmap
