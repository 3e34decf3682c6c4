#include "genusmap/uv/distortion_cones.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "disk_laplacian.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

ConePlacement place_cones(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                          const SurfaceGraph& graph, const std::vector<int>& loop, const ConeOptions& options,
                          const std::vector<char>& blocked) {
  if (options.max_cones < 0) throw std::invalid_argument("max_cones must be >= 0");
  if (!(options.max_scale >= 1.0)) throw std::invalid_argument("max_scale must be >= 1");
  if (!blocked.empty() && blocked.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("blocked needs one flag per edge");
  ConePlacement out;
  if (loop.size() < 3) return out;
  // The exact cotangent weights predict what the conformal maps will do; on a mesh with so many obtuse angles that
  // they are not positive definite, weights clamped positive still place the cones sensibly.
  uv_internal::DiskLaplacian d = uv_internal::disk_laplacian(V, F, graph, loop);
  const int interior = d.interior();
  if (interior == 0) return out;
  SparseSolver solver;
  try {
    solver.factor(d.Aii);
  } catch (const std::runtime_error&) {
    d = uv_internal::disk_laplacian(V, F, graph, loop, 1e-8);
    solver.factor(d.Aii);
  }
  {
    const std::vector<int> order = solver.ordering();
    if (order.size() == static_cast<size_t>(interior)) {
      out.elimination_rank.assign(static_cast<size_t>(graph.vertex_count), -1);
      for (int step = 0; step < interior; ++step) out.elimination_rank[d.interior_vertex[order[step]]] = step;
    }
  }
  const Eigen::VectorXd u0 = solver.solve(-d.interior_curvature()).col(0);
  if (!u0.allFinite()) throw std::runtime_error("the scale factor solve produced non-finite values");

  // A cone can sit at an interior vertex with an edge a seam may use.
  std::vector<char> candidate(static_cast<size_t>(interior), 0);
  for (int i = 0; i < interior; ++i) {
    const int v = d.interior_vertex[i];
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j)
      if (blocked.empty() || !blocked[graph.vertex_edges[j]]) candidate[i] = 1;
  }
  const double limit = std::log(options.max_scale);
  Eigen::VectorXd u = u0;
  Eigen::MatrixXd G(interior, 0);  // Green's functions of the cones: column c solves Aii g = e_cone(c)
  std::vector<int> cone_index;
  auto largest = [&](bool candidates_only) {
    int best = -1;
    for (int i = 0; i < interior; ++i)
      if ((!candidates_only || candidate[i]) && (best < 0 || std::abs(u[i]) > std::abs(u[best]))) best = i;
    return best;
  };
  const int first = largest(false);
  out.scale_before = std::exp(std::abs(u0[first]));
  while (static_cast<int>(cone_index.size()) < options.max_cones) {
    const int v = largest(true);
    if (v < 0 || std::abs(u[v]) <= limit) break;
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(interior, 1);
    e(v, 0) = 1.0;
    const Eigen::VectorXd g = solver.solve(e).col(0);
    G.conservativeResize(Eigen::NoChange, G.cols() + 1);
    G.col(G.cols() - 1) = g;
    cone_index.push_back(v);
    // u = u0 - G (G_CC)^-1 u0_C: zero at every cone, A u = -K everywhere else.
    const Eigen::Index c = static_cast<Eigen::Index>(cone_index.size());
    Eigen::MatrixXd Gcc(c, c);
    Eigen::VectorXd u0c(c);
    for (Eigen::Index a = 0; a < c; ++a) {
      u0c[a] = u0[cone_index[a]];
      for (Eigen::Index b = 0; b < c; ++b) Gcc(a, b) = G(cone_index[a], b);
    }
    u = u0 - G * Gcc.partialPivLu().solve(u0c);
  }
  const int last = largest(false);
  out.scale_after = std::exp(std::abs(u[last]));
  if (static_cast<int>(cone_index.size()) == options.max_cones && std::abs(u[largest(true)]) > limit)
    out.note = "the cone budget (" + std::to_string(options.max_cones) + ") was reached";
  for (int i : cone_index) out.cones.push_back(d.interior_vertex[i]);
  return out;
}

ConeJoin join_cones(const SurfaceGraph& graph, const std::vector<int>& loop, const std::vector<int>& cones,
                    const std::vector<char>& blocked) {
  if (!blocked.empty() && blocked.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("blocked needs one flag per edge");
  ConeJoin out;
  if (cones.empty()) return out;
  std::vector<double> weights = graph.edge_length;
  for (int e = 0; e < graph.edge_count(); ++e)
    if (!blocked.empty() && blocked[e]) weights[e] = kBlocked;
  // Nearest first: every path ends at the boundary or at a path already taken. Each path's vertices become sources
  // of the search, which stops once the cones still to join have their final distances.
  GrowingShortestPaths search(graph, weights);
  search.add_sources(loop, cones);
  std::vector<char> in_tree(static_cast<size_t>(graph.vertex_count), 0);
  for (int v : loop) in_tree[v] = 1;
  std::vector<int> pending = cones;
  std::vector<char> joined(static_cast<size_t>(graph.vertex_count), 0);
  while (!pending.empty()) {
    const ShortestPaths& paths = search.paths();
    size_t nearest = 0;
    for (size_t i = 1; i < pending.size(); ++i)
      if (paths.distance[pending[i]] < paths.distance[pending[nearest]]) nearest = i;
    const int cone = pending[nearest];
    pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(nearest));
    if (in_tree[cone]) {  // already on an earlier path
      joined[cone] = 1;
      continue;
    }
    if (!std::isfinite(paths.distance[cone])) {
      out.note = "a cone could not be joined to the boundary without crossing a blocked edge";
      continue;
    }
    const std::vector<int> path = paths.path_to_source(cone);
    std::vector<int> fresh;
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      out.seams.push_back({std::min(path[i], path[i + 1]), std::max(path[i], path[i + 1])});
      if (!in_tree[path[i]]) {
        in_tree[path[i]] = 1;
        fresh.push_back(path[i]);
      }
    }
    search.add_sources(fresh, pending);
    joined[cone] = 1;
  }
  for (int c : cones)  // in the given order
    if (joined[c]) out.cones.push_back(c);
  return out;
}

DistortionCones distortion_cones(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                 const SurfaceGraph& graph, const std::vector<int>& loop, const ConeOptions& options,
                                 const std::vector<char>& blocked) {
  const ConePlacement placed = place_cones(V, F, graph, loop, options, blocked);
  ConeJoin joined = join_cones(graph, loop, placed.cones, blocked);
  DistortionCones out;
  out.cones = std::move(joined.cones);
  out.seams = std::move(joined.seams);
  out.scale_before = placed.scale_before;
  out.scale_after = placed.scale_after;
  out.note = placed.note.empty() ? joined.note : placed.note;
  return out;
}

}  // namespace genusmap
