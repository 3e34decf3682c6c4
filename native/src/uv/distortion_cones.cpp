#include "genusmap/uv/distortion_cones.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "disk_laplacian.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

struct ConePlacer::Data {
  uv_internal::DiskLaplacian d;
  SparseSolver solver;
  Eigen::VectorXd u0;                    // per interior unknown: u without cones
  std::vector<char> candidate;           // per interior unknown: a cone may sit there (an edge a seam may use)
  std::vector<int> rank;                 // per disk vertex: elimination step
  std::map<int, Eigen::VectorXd> green;  // per interior unknown used as a cone: g solving Aii g = e_cone
  bool exact = true;                     // d holds the exact cotangent weights
  bool lent = false;                     // the solver holds a restricted block (lend_factor), not Aii

  const Eigen::VectorXd& green_of(int i) {
    auto it = green.find(i);
    if (it != green.end()) return it->second;
    if (lent) {
      solver.refactor(d.Aii);
      lent = false;
    }
    Eigen::MatrixXd e = Eigen::MatrixXd::Zero(d.interior(), 1);
    e(i, 0) = 1.0;
    return green.emplace(i, solver.solve(e).col(0)).first->second;
  }
  // u with cones at the interior unknowns `cones`: u = u0 - G (G_CC)^-1 u0_C, zero at every cone, A u = -K
  // everywhere else.
  Eigen::VectorXd u(const std::vector<int>& cones) {
    const Eigen::Index c = static_cast<Eigen::Index>(cones.size());
    if (c == 0) return u0;
    Eigen::MatrixXd G(d.interior(), c);
    for (Eigen::Index b = 0; b < c; ++b) G.col(b) = green_of(cones[b]);
    Eigen::MatrixXd Gcc(c, c);
    Eigen::VectorXd u0c(c);
    for (Eigen::Index a = 0; a < c; ++a) {
      u0c[a] = u0[cones[a]];
      for (Eigen::Index b = 0; b < c; ++b) Gcc(a, b) = G(cones[a], b);
    }
    return u0 - G * Gcc.partialPivLu().solve(u0c);
  }
  // The interior unknown of largest |u| (of the candidates only, not excluded and not a cone, if asked); -1 if none.
  int largest(const Eigen::VectorXd& u, bool candidates_only, const std::vector<char>& excluded,
              const std::vector<char>& is_cone) const {
    int best = -1;
    for (int i = 0; i < d.interior(); ++i) {
      if (candidates_only && (!candidate[i] || is_cone[i] || (!excluded.empty() && excluded[d.interior_vertex[i]])))
        continue;
      if (best < 0 || std::abs(u[i]) > std::abs(u[best])) best = i;
    }
    return best;
  }
  // The interior unknowns of disk vertices `cones`.
  std::vector<int> unknowns(const std::vector<int>& cones) const {
    std::vector<int> out;
    for (int v : cones) {
      const int i = v >= 0 && v < static_cast<int>(d.index.size()) ? d.index[v] : -1;
      if (i < 0) throw std::invalid_argument("cone " + std::to_string(v) + " is not an interior vertex of the disk");
      out.push_back(i);
    }
    return out;
  }
};

ConePlacer::ConePlacer(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                       const SurfaceGraph& graph, const std::vector<int>& loop, const std::vector<char>& blocked,
                       const std::vector<int>& vertex_rank)
    : d_(std::make_unique<Data>()) {
  if (!blocked.empty() && blocked.size() != static_cast<size_t>(graph.edge_count()))
    throw std::invalid_argument("blocked needs one flag per edge");
  if (loop.size() < 3) return;
  Data& D = *d_;
  // The exact cotangent weights predict what the conformal maps will do; on a mesh with so many obtuse angles that
  // they are not positive definite, weights clamped positive still place the cones sensibly.
  D.d = uv_internal::disk_laplacian(V, F, graph, loop);
  const int interior = D.d.interior();
  if (interior == 0) return;
  const std::vector<int> given = ranked_order(vertex_rank, D.d.interior_vertex);  // empty: order itself
  try {
    D.solver.factor(D.d.Aii, given);
  } catch (const std::runtime_error&) {
    D.d = uv_internal::disk_laplacian(V, F, graph, loop, 1e-8);
    D.exact = false;
    D.solver.factor(D.d.Aii, given);
  }
  const std::vector<int> order = D.solver.ordering();
  if (order.size() == static_cast<size_t>(interior)) {
    D.rank.assign(static_cast<size_t>(graph.vertex_count), -1);
    for (int step = 0; step < interior; ++step) D.rank[D.d.interior_vertex[order[step]]] = step;
  }
  D.u0 = D.solver.solve(-D.d.interior_curvature()).col(0);
  if (!D.u0.allFinite()) throw std::runtime_error("the scale factor solve produced non-finite values");
  // A cone can sit at an interior vertex with an edge a seam may use.
  D.candidate.assign(static_cast<size_t>(interior), 0);
  for (int i = 0; i < interior; ++i) {
    const int v = D.d.interior_vertex[i];
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j)
      if (blocked.empty() || !blocked[graph.vertex_edges[j]]) D.candidate[i] = 1;
  }
}

ConePlacer::~ConePlacer() = default;

std::vector<int> ConePlacer::extend(const std::vector<int>& cones, int budget, double max_scale,
                                    const std::vector<char>& excluded) {
  Data& D = *d_;
  std::vector<int> added;
  if (D.d.interior() == 0) return added;
  std::vector<int> set = D.unknowns(cones);
  std::vector<char> is_cone(static_cast<size_t>(D.d.interior()), 0);
  for (int i : set) is_cone[i] = 1;
  const double limit = std::log(max_scale);
  Eigen::VectorXd u = D.u(set);
  while (static_cast<int>(added.size()) < budget) {
    const int v = D.largest(u, true, excluded, is_cone);
    if (v < 0 || std::abs(u[v]) <= limit) break;
    set.push_back(v);
    is_cone[v] = 1;
    added.push_back(D.d.interior_vertex[v]);
    u = D.u(set);
  }
  return added;
}

double ConePlacer::scale(const std::vector<int>& cones) {
  Data& D = *d_;
  if (D.d.interior() == 0) return 1.0;
  const Eigen::VectorXd u = D.u(D.unknowns(cones));
  return std::exp(std::abs(u[D.largest(u, false, {}, {})]));
}

double ConePlacer::candidate_scale(const std::vector<int>& cones, const std::vector<char>& excluded) {
  Data& D = *d_;
  if (D.d.interior() == 0) return 1.0;
  const std::vector<int> set = D.unknowns(cones);
  std::vector<char> is_cone(static_cast<size_t>(D.d.interior()), 0);
  for (int i : set) is_cone[i] = 1;
  const Eigen::VectorXd u = D.u(set);
  const int v = D.largest(u, true, excluded, is_cone);
  return v < 0 ? 1.0 : std::exp(std::abs(u[v]));
}

const std::vector<int>& ConePlacer::elimination_rank() const { return d_->rank; }

LentFactor ConePlacer::lend_factor(const std::vector<char>& kept) {
  Data& D = *d_;
  LentFactor out;
  const int interior = D.d.interior();
  if (!D.exact || interior == 0 || kept.size() != D.d.index.size()) return out;
  std::vector<char> dropped(static_cast<size_t>(interior));
  for (int i = 0; i < interior; ++i) dropped[i] = !kept[D.d.interior_vertex[i]];
  // The same pattern (dropped entries become explicit zeros), so the symbolic factorization is reused.
  Eigen::SparseMatrix<double> block = D.d.Aii;
  for (Eigen::Index j = 0; j < block.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(block, j); it; ++it)
      if (dropped[it.row()] || dropped[j]) it.valueRef() = it.row() == j ? 1.0 : 0.0;
  D.lent = true;
  try {
    D.solver.refactor(block);
  } catch (const std::runtime_error&) {
    return out;  // the next Green's function restores Aii
  }
  out.solver = &D.solver;
  out.rows = interior;
  out.row.assign(D.d.index.size(), -1);
  for (size_t v = 0; v < kept.size(); ++v)
    if (kept[v] && D.d.index[v] >= 0) out.row[v] = D.d.index[v];
  return out;
}

ConePlacement place_cones(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                          const SurfaceGraph& graph, const std::vector<int>& loop, const ConeOptions& options,
                          const std::vector<char>& blocked) {
  if (options.max_cones < 0) throw std::invalid_argument("max_cones must be >= 0");
  if (!(options.max_scale >= 1.0)) throw std::invalid_argument("max_scale must be >= 1");
  ConePlacer placer(V, F, graph, loop, blocked);
  ConePlacement out;
  out.elimination_rank = placer.elimination_rank();
  out.scale_before = placer.scale({});
  out.cones = placer.extend({}, options.max_cones, options.max_scale);
  out.scale_after = placer.scale(out.cones);
  if (static_cast<int>(out.cones.size()) == options.max_cones &&
      std::log(placer.candidate_scale(out.cones)) > std::log(options.max_scale))
    out.note = "the cone budget (" + std::to_string(options.max_cones) + ") was reached";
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
