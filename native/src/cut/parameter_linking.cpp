#include "genusmap/cut/parameter_linking.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>

#include "genusmap/cut/boundary_linking.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/topology/graph_components.h"

namespace genusmap {
namespace {

// Tutte embedding (uniform weights) of the disk made of the cut mesh and one cone per hole, the outer loop fixed on
// the unit circle by arc length. Returns #cut-mesh-vertices (+ cones) by 2 positions.
Eigen::MatrixX2d tutte_disk(const CutMesh& cut, const std::vector<std::vector<int>>& loops, size_t outer) {
  const int n = static_cast<int>(cut.positions.rows());
  const int cones = static_cast<int>(loops.size()) - 1;
  const int total = n + cones;
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(total));
  auto link = [&](int a, int b) {
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  };
  for (Eigen::Index f = 0; f < cut.faces.rows(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = cut.faces(f, i), b = cut.faces(f, (i + 1) % 3);
      if (a < b) link(a, b);
    }
  // boundary edges appear in one face only: the loop above added each edge once per face, so interior edges twice
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  int cone = n;
  for (size_t l = 0; l < loops.size(); ++l) {
    if (l == outer) continue;
    for (int v : loops[l]) link(v, cone);
    ++cone;
  }
  // fixed outer loop
  Eigen::MatrixX2d uv = Eigen::MatrixX2d::Zero(total, 2);
  std::vector<int> slot(static_cast<size_t>(total), 0);
  const std::vector<int>& boundary = loops[outer];
  double perimeter = 0.0;
  std::vector<double> at(boundary.size() + 1, 0.0);
  for (size_t i = 0; i < boundary.size(); ++i) {
    perimeter += (cut.positions.row(boundary[i]) - cut.positions.row(boundary[(i + 1) % boundary.size()])).norm();
    at[i + 1] = perimeter;
  }
  for (size_t i = 0; i < boundary.size(); ++i) {
    const double t = 2.0 * M_PI * at[i] / std::max(perimeter, 1e-300);
    uv.row(boundary[i]) << std::cos(t), std::sin(t);
    slot[boundary[i]] = -1;
  }
  int free_count = 0;
  for (int v = 0; v < total; ++v)
    if (slot[v] == 0) slot[v] = free_count++ + 1;
  for (int v = 0; v < total; ++v)
    if (slot[v] > 0) --slot[v];
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(free_count, 2);
  for (int v = 0; v < total; ++v) {
    if (slot[v] < 0) continue;
    entries.emplace_back(slot[v], slot[v], static_cast<double>(neighbours[v].size()));
    for (int w : neighbours[v]) {
      if (slot[w] >= 0)
        entries.emplace_back(slot[v], slot[w], -1.0);
      else
        rhs.row(slot[v]) += uv.row(w);
    }
  }
  Eigen::SparseMatrix<double> A(free_count, free_count);
  A.setFromTriplets(entries.begin(), entries.end());
  SparseSolver solver;
  solver.factor(A);
  const Eigen::MatrixXd x = solver.solve(rhs);
  for (int v = 0; v < total; ++v)
    if (slot[v] >= 0) uv.row(v) = x.row(slot[v]);
  return uv;
}

double point_segment_distance(const Eigen::RowVector2d& p, const Eigen::RowVector2d& a, const Eigen::RowVector2d& b) {
  const Eigen::RowVector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

}  // namespace

bool link_boundaries_in_parameter_domain(const Eigen::Ref<const RowMatrixX3d>& V,
                                         const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                         std::vector<char>& seam, const std::vector<double>& weights) {
  const CutMesh cut = cut_open(V, F, graph, seam, false);
  const SurfaceGraph cut_graph = build_surface_graph(cut.positions, cut.faces);
  const std::vector<std::vector<int>> loops = boundary_loops(cut_graph);
  const int chi = euler_characteristic(cut_graph);
  if (face_components(cut_graph) != 1 || chi != 2 - static_cast<int>(loops.size())) return false;  // genus 0
  if (loops.size() <= 1) return true;
  const size_t outer = longest_loop(cut.positions, loops);
  const Eigen::MatrixX2d uv = tutte_disk(cut, loops, outer);
  std::vector<double> cut_weights(static_cast<size_t>(cut_graph.edge_count()), kBlocked);
  std::vector<int> original_edge(static_cast<size_t>(cut_graph.edge_count()), -1);
  double mean_uv_length = 0.0;
  for (int e = 0; e < cut_graph.edge_count(); ++e) {
    const auto [a, b] = cut_graph.edge_vertices[e];
    original_edge[e] = find_edge(graph, cut.vertex_origin[a], cut.vertex_origin[b]);
    mean_uv_length += (uv.row(a) - uv.row(b)).norm();
    if (original_edge[e] >= 0 && weights[original_edge[e]] < kBlocked)
      cut_weights[e] = (uv.row(a) - uv.row(b)).norm();  // lengths in the parameter domain
  }
  mean_uv_length /= std::max(cut_graph.edge_count(), 1);

  std::vector<int> loop_of(static_cast<size_t>(cut_graph.vertex_count), -1);
  for (size_t l = 0; l < loops.size(); ++l)
    for (int v : loops[l]) loop_of[v] = static_cast<int>(l);
  std::vector<char> merged(loops.size(), 0);
  merged[outer] = 1;
  std::vector<int> joined(loops[outer].begin(), loops[outer].end());  // vertices of the boundary set joined so far
  for (size_t step = 1; step < loops.size(); ++step) {
    // the shortest straight cut from the joined set to the nearest remaining hole, between vertices
    double best = kBlocked;
    int from = -1, to = -1;
    for (size_t l = 0; l < loops.size(); ++l) {
      if (merged[l]) continue;
      for (int q : loops[l])
        for (int p : joined) {
          const double d = (uv.row(p) - uv.row(q)).squaredNorm();
          if (d < best) {
            best = d;
            from = p;
            to = q;
          }
        }
    }
    if (from < 0) return false;
    // back on the mesh: the edge path from `from` to `to` inside a corridor around the segment, widened as needed
    std::vector<int> path;
    for (double width = 2.0; width <= 64.0 && path.empty(); width *= 2.0) {
      std::vector<double> corridor = cut_weights;
      const double radius = width * mean_uv_length;
      for (int e = 0; e < cut_graph.edge_count(); ++e) {
        const auto [a, b] = cut_graph.edge_vertices[e];
        if (point_segment_distance(uv.row(a), uv.row(from), uv.row(to)) > radius ||
            point_segment_distance(uv.row(b), uv.row(from), uv.row(to)) > radius)
          corridor[e] = kBlocked;
      }
      const ShortestPaths sp = shortest_paths(cut_graph, {from}, corridor);
      if (sp.distance[to] < kBlocked) path = sp.path_to_source(to);
    }
    if (path.empty()) {
      const ShortestPaths sp = shortest_paths(cut_graph, {from}, cut_weights);
      if (!(sp.distance[to] < kBlocked)) return false;
      path = sp.path_to_source(to);
    }
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const int e = find_edge(cut_graph, path[i], path[i + 1]);
      if (e >= 0 && original_edge[e] >= 0 && !cut_graph.is_boundary(e)) seam[original_edge[e]] = 1;
    }
    merged[loop_of[to]] = 1;
    joined.insert(joined.end(), loops[loop_of[to]].begin(), loops[loop_of[to]].end());
    joined.insert(joined.end(), path.begin(), path.end());
  }
  return true;
}

}  // namespace genusmap
