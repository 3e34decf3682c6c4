#include "genusmap/cut/cut_open.h"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

#include "common/union_find.h"
#include "genusmap/mesh/build_mesh.h"

namespace genusmap {

namespace {

// The corner (3 f + k) of face f at vertex v.
int corner_of(const Eigen::Ref<const RowMatrixX3i>& F, int f, int v) {
  for (int k = 0; k < 3; ++k)
    if (F(f, k) == v) return 3 * f + k;
  return -1;
}

// Corners glued across every interior edge that is not a seam: each class of corners is one vertex of the surface
// cut along the seams (a fan of corners around one vertex, so the cut surface is manifold).
UnionFind glued_corners(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                        const std::vector<char>& seam) {
  UnionFind corners(static_cast<size_t>(3 * F.rows()));
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (seam[e] || graph.is_boundary(e)) continue;
    const int f = graph.edge_faces[e][0], g = graph.edge_faces[e][1];
    for (int v : graph.edge_vertices[e]) corners.unite(corner_of(F, f, v), corner_of(F, g, v));
  }
  return corners;
}

}  // namespace

CutMesh cut_open(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                 const SurfaceGraph& graph, const std::vector<char>& seam, bool analyse) {
  const int m = static_cast<int>(F.rows());
  UnionFind corners = glued_corners(F, graph, seam);
  CutMesh cut;
  std::vector<int> id(static_cast<size_t>(3 * m), -1);
  std::vector<int> origin;
  cut.faces.resize(m, 3);
  for (int c = 0; c < 3 * m; ++c) {
    const int r = corners.find(c);
    if (id[r] < 0) {
      id[r] = static_cast<int>(origin.size());
      origin.push_back(F(c / 3, c % 3));
    }
    cut.faces(c / 3, c % 3) = id[r];
  }
  cut.vertex_origin = Eigen::Map<VectorXi>(origin.data(), static_cast<Eigen::Index>(origin.size()));
  cut.positions.resize(cut.vertex_origin.size(), 3);
  for (Eigen::Index v = 0; v < cut.vertex_origin.size(); ++v) cut.positions.row(v) = V.row(cut.vertex_origin[v]);
  if (!analyse) return cut;
  // verification from scratch: the same building and topology code as for the user's meshes
  MeshBuildOptions build;
  build.halfedge = false;  // only the topology is needed
  const Mesh built = build_mesh(cut.positions, cut.faces, build);
  cut.topology = analyze_topology(built);
  return cut;
}

int cut_disk_count(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph, const std::vector<char>& seam) {
  const int m = static_cast<int>(F.rows());
  if (m == 0) return 0;
  // Vertices of the cut: the corner classes. Edges: the surface's, each interior seam twice, except a seam that
  // splits neither of its vertices (an isolated slit: both copies join the same two cut vertices, so cut_open's faces
  // share the edge again). Faces: the same. Pieces: faces joined across every edge the cut does not split.
  UnionFind corners = glued_corners(F, graph, seam);
  UnionFind faces(static_cast<size_t>(m));
  std::vector<char> split(static_cast<size_t>(graph.edge_count()), 0);
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (graph.is_boundary(e)) continue;
    const int f = graph.edge_faces[e][0], g = graph.edge_faces[e][1];
    if (seam[e])
      for (int v : graph.edge_vertices[e])
        split[e] = split[e] || corners.find(corner_of(F, f, v)) != corners.find(corner_of(F, g, v));
    if (!split[e]) faces.unite(f, g);
  }
  // chi = vertices - edges + faces per piece (a corner class lies in one piece: its faces are joined across edges
  // that are not seams)
  std::vector<std::int64_t> chi(static_cast<size_t>(m), 0);
  for (int c = 0; c < 3 * m; ++c)
    if (corners.find(c) == c) ++chi[faces.find(c / 3)];
  for (int e = 0; e < graph.edge_count(); ++e)
    for (int f : graph.edge_faces[e]) {
      if (f < 0) continue;
      if (split[e] || graph.is_boundary(e) || f == graph.edge_faces[e][0]) --chi[faces.find(f)];
    }
  for (int f = 0; f < m; ++f) ++chi[faces.find(f)];
  // A connected orientable manifold surface with chi = 2 - 2 genus - boundaries = 1 has genus 0 and one boundary.
  int pieces = 0;
  for (int f = 0; f < m; ++f) {
    if (faces.find(f) != f) continue;
    if (chi[f] != 1) return -1;
    ++pieces;
  }
  return pieces;
}

bool cut_is_disk(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph, const std::vector<char>& seam) {
  return cut_disk_count(F, graph, seam) == 1;
}

std::vector<char> seam_flags(const SurfaceGraph& graph, const VectorXi& origin,
                             const std::vector<std::array<int, 2>>& pairs) {
  auto key = [](int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
           static_cast<std::uint32_t>(std::max(a, b));
  };
  std::vector<std::pair<std::uint64_t, int>> edges(static_cast<size_t>(graph.edge_count()));
  for (int e = 0; e < graph.edge_count(); ++e)
    edges[e] = {key(origin[graph.edge_vertices[e][0]], origin[graph.edge_vertices[e][1]]), e};
  std::sort(edges.begin(), edges.end());
  std::vector<char> seam(static_cast<size_t>(graph.edge_count()), 0);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const std::uint64_t want = key(pairs[k][0], pairs[k][1]);
    auto it = std::lower_bound(edges.begin(), edges.end(), std::make_pair(want, -1));
    if (it == edges.end() || it->first != want)
      throw std::invalid_argument("seam " + std::to_string(k) + " (" + std::to_string(pairs[k][0]) + ", " +
                                  std::to_string(pairs[k][1]) + ") is not an edge of the mesh");
    for (; it != edges.end() && it->first == want; ++it) seam[it->second] = 1;
  }
  return seam;
}

}  // namespace genusmap
