#include "genusmap/cut/fill_holes.h"

#include "common/union_find.h"

#include <numeric>
#include <vector>

namespace genusmap {

FilledSurface fill_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph) {
  const int n = graph.vertex_count;
  // boundary loops: boundary edges joined at their shared vertices
  UnionFind loops(static_cast<size_t>(n));
  auto find = [&](int x) { return loops.find(x); };
  std::vector<int> boundary_edges;
  for (int e = 0; e < graph.edge_count(); ++e)
    if (graph.is_boundary(e)) {
      boundary_edges.push_back(e);
      loops.unite(graph.edge_vertices[e][0], graph.edge_vertices[e][1]);
    }
  std::vector<int> cone_of_root(static_cast<size_t>(n), -1);
  std::vector<Eigen::RowVector3d> centroid;
  std::vector<int> members;
  for (int e : boundary_edges) {
    const int r = find(graph.edge_vertices[e][0]);
    if (cone_of_root[r] < 0) {
      cone_of_root[r] = static_cast<int>(centroid.size());
      centroid.push_back(Eigen::RowVector3d::Zero());
      members.push_back(0);
    }
    // each boundary vertex has two boundary edges: add half of each endpoint per edge
    centroid[cone_of_root[r]] += 0.5 * (V.row(graph.edge_vertices[e][0]) + V.row(graph.edge_vertices[e][1]));
    ++members[cone_of_root[r]];
  }
  FilledSurface out;
  out.original_vertices = n;
  out.cones = static_cast<int>(centroid.size());
  out.positions.resize(n + out.cones, 3);
  out.positions.topRows(n) = V;
  for (int c = 0; c < out.cones; ++c) out.positions.row(n + c) = centroid[c] / members[c];
  out.faces.resize(F.rows() + static_cast<Eigen::Index>(boundary_edges.size()), 3);
  out.faces.topRows(F.rows()) = F;
  Eigen::Index row = F.rows();
  for (int e : boundary_edges) {
    const int a = graph.edge_vertices[e][0], b = graph.edge_vertices[e][1];
    const int cone = n + cone_of_root[find(a)];
    // the existing face runs a->b (slot 0) or b->a (slot 1); the cone face runs the edge the other way
    if (graph.edge_faces[e][0] >= 0)
      out.faces.row(row++) << b, a, cone;
    else
      out.faces.row(row++) << a, b, cone;
  }
  return out;
}

}  // namespace genusmap
