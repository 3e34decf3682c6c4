#include "genusmap/uv/symmetric_dirichlet.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "genusmap/common/stopwatch.h"
#include "genusmap/geometry/polygon_triangulation.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/uv/uv_overlaps.h"
#include "uv/map_energy.h"

namespace genusmap {

using namespace uv_internal;

double symmetric_dirichlet_energy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                  const Eigen::Ref<const RowMatrixX2d>& uv) {
  const Frames fr = local_frames(V, F);
  const RowMatrixX2d copy = uv;
  return fr.total_area > 0.0 ? energy_sum(fr, F, copy, 0.0) / fr.total_area : kInf;
}

namespace {

// The proximal weight mu of mu m_i |x_i - x_i^k|^2: a millionth of the proxy's scale at an isometry (SLIM weights
// w^2 = 4 there), per unit area. Taken from the isometric scale rather than the current proxy, whose trace a few
// collapsed triangles (w^2 ~ s^-3) can dominate, which would freeze everything else.
double proximal_weight(const Frames& fr) {
  double trace = 0.0;
  for (size_t t = 0; t < fr.area.size(); ++t)
    for (int k = 0; k < 3; ++k)
      trace += 2.0 * 4.0 * fr.area[t] * (fr.g[t][0][k] * fr.g[t][0][k] + fr.g[t][1][k] * fr.g[t][1][k]);
  return 1e-6 * trace / std::max(fr.total_area, 1e-300);
}

// SLIM's per-triangle proxy: M = W^T W and the closest rotation R of the Jacobian J (a b; c d), for the energy
// |J|^2 (1 + det^-2) + beta (|J|^2 / det - 2). Weights w_i^2 = (df/ds_i) / (2 (s_i - 1)): for symmetric Dirichlet
// alone (1 + s)(1 + s^2) / s^3; the conformal term adds beta (s_i^2 - s_j^2) / (s_i^2 s_j) to df/ds_i and is clamped
// where it would make the weight negative or unbounded (s_i near 1); the line search on the true energy keeps descent.
struct Proxy {
  double m00, m01, m11;           // M
  double mr00, mr01, mr10, mr11;  // M R
  double cr, sr;                  // R = [[cr, -sr], [sr, cr]]
};

inline Proxy slim_proxy(const std::array<double, 4>& J, double beta) {
  const SignedSvd2 svd = signed_svd(J);  // J = Rot(phi) diag(s1, s2) Rot(tb - phi); Rot(tb) is the closest rotation
  const double s1 = svd.sigma1, s2 = std::max(svd.sigma2, 1e-300);
  const double phi = svd.phi, tb = svd.rotation;
  auto w2 = [beta](double si, double sj) {
    const double sd = (1.0 + si) * (1.0 + si * si) / (si * si * si);
    if (beta == 0.0) return sd;
    const double denominator = 2.0 * (si - 1.0);
    const double mips = beta * (si * si - sj * sj) / (si * si * sj);
    const double w = std::abs(denominator) > 1e-8 ? sd + mips / denominator : sd;
    return std::clamp(w, 1e-3 * sd, 1e3 * sd);
  };
  const double w1 = w2(s1, s2), w22 = w2(s2, s1);
  const double cu = std::cos(phi), su = std::sin(phi);
  Proxy p;
  p.m00 = w1 * cu * cu + w22 * su * su;
  p.m11 = w1 * su * su + w22 * cu * cu;
  p.m01 = (w1 - w22) * cu * su;
  const double cr = std::cos(tb), sr = std::sin(tb);  // R = [[cr, -sr], [sr, cr]]
  p.mr00 = p.m00 * cr + p.m01 * sr;
  p.mr01 = -p.m00 * sr + p.m01 * cr;
  p.mr10 = p.m01 * cr + p.m11 * sr;
  p.mr11 = -p.m01 * sr + p.m11 * cr;
  p.cr = cr;
  p.sr = sr;
  return p;
}

// The starting map scaled so that UV area = 3D area (the symmetric Dirichlet energy is not scale invariant).
RowMatrixX2d area_scaled(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F,
                         const Eigen::Ref<const RowMatrixX2d>& uv) {
  double uv_area = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const double d = uv_det(F, uv, t);
    if (!(d > 0.0))
      throw std::invalid_argument("the initial map flips triangle " + std::to_string(t) + " of the chart");
    uv_area += 0.5 * d;
  }
  return uv * std::sqrt(fr.total_area / uv_area);
}

// The proxy sum_t A_t |W (J - R)|^2 gathered per vertex and per edge: the symmetric 2x2 blocks (m00, m01, m11) of its
// matrix, one per vertex and one per edge, and its right-hand side (u_0, v_0, u_1, ...).
struct ProxyBlocks {
  std::vector<std::array<double, 3>> vertex, edge;
  Eigen::VectorXd rhs;
};

// Gathers the proxy of the map uv; with `isotropic`, SLIM's isotropic proxy W = w I (w^2 the mean of the two weights).
void assemble_proxy(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                    const RowMatrixX2d& uv, double beta, bool isotropic, ProxyBlocks& blocks) {
  blocks.vertex.assign(static_cast<size_t>(graph.vertex_count), {0, 0, 0});
  blocks.edge.assign(static_cast<size_t>(graph.edge_count()), {0, 0, 0});
  blocks.rhs.setZero(2 * graph.vertex_count);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const double At = fr.area[t];
    if (At == 0.0) continue;
    Proxy p = slim_proxy(jacobian(fr, F, uv, t), beta);
    if (isotropic) {
      const double w = 0.5 * (p.m00 + p.m11);
      p.m00 = p.m11 = w;
      p.m01 = 0.0;
      p.mr00 = p.mr11 = w * p.cr;
      p.mr01 = -w * p.sr;
      p.mr10 = w * p.sr;
    }
    const auto& g = fr.g[t];
    for (int k = 0; k < 3; ++k) {
      const int vk = F(t, k);
      const double gk0 = g[0][k], gk1 = g[1][k];
      blocks.rhs[2 * vk] += At * (p.mr00 * gk0 + p.mr01 * gk1);
      blocks.rhs[2 * vk + 1] += At * (p.mr10 * gk0 + p.mr11 * gk1);
      const double kkk = At * (gk0 * gk0 + gk1 * gk1);
      auto& vb = blocks.vertex[vk];
      vb[0] += kkk * p.m00;
      vb[1] += kkk * p.m01;
      vb[2] += kkk * p.m11;
      // side k joins corners k and k+1
      const int l = (k + 1) % 3;
      const double kkl = At * (gk0 * g[0][l] + gk1 * g[1][l]);
      auto& eb = blocks.edge[graph.face_edges[t][k]];
      eb[0] += kkl * p.m00;
      eb[1] += kkl * p.m01;
      eb[2] += kkl * p.m11;
    }
  }
}

// Solves the proxy plus a small proximal term mu m_i |x_i - x_i^k|^2 (it removes the translations from the proxy's
// null space) for the next map x, and returns the search direction x - uv. The full proxy couples u and v (2n x 2n,
// unknowns interleaved: one 2x2 block per vertex and per edge, both orientations); the isotropic proxy decouples them
// into one n x n system with the Laplacian's pattern and two right-hand sides, about a third of the cost per
// iteration. Each system's pattern is analysed once, when first needed, and later iterations only refactor it.
class ProxySolver {
 public:
  ProxySolver(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph)
      : graph_(graph), mu_(proximal_weight(fr)), vertex_area_(static_cast<size_t>(graph.vertex_count), 0.0) {
    for (Eigen::Index t = 0; t < F.rows(); ++t)
      for (int k = 0; k < 3; ++k) vertex_area_[F(t, k)] += fr.area[t] / 3.0;
  }

  /// Non-finite where the solve failed. Records the "refine: assemble" and "refine: factor and solve" laps.
  RowMatrixX2d direction(const ProxyBlocks& blocks, const RowMatrixX2d& uv, bool isotropic, Stopwatch& clock) {
    return isotropic ? isotropic_direction(blocks, uv, clock) : full_direction(blocks, uv, clock);
  }

 private:
  // at least 1e-12 of the vertex's own diagonal, so the factorization stays numerically definite next to collapsed
  // triangles (weights ~ s^-3)
  double proximal(const ProxyBlocks& blocks, int v) const {
    return std::max(mu_ * vertex_area_[v], 1e-12 * (blocks.vertex[v][0] + blocks.vertex[v][2])) + 1e-300;
  }

  RowMatrixX2d isotropic_direction(const ProxyBlocks& blocks, const RowMatrixX2d& uv, Stopwatch& clock) {
    const int n = graph_.vertex_count;
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::MatrixXd b(n, 2);
    for (int v = 0; v < n; ++v) {
      const double prox = proximal(blocks, v);
      entries.emplace_back(v, v, blocks.vertex[v][0] + prox);
      b(v, 0) = blocks.rhs[2 * v] + prox * uv(v, 0);
      b(v, 1) = blocks.rhs[2 * v + 1] + prox * uv(v, 1);
    }
    for (int e = 0; e < graph_.edge_count(); ++e) {
      const auto [va, vb] = graph_.edge_vertices[e];
      entries.emplace_back(va, vb, blocks.edge[e][0]);
      entries.emplace_back(vb, va, blocks.edge[e][0]);
    }
    Eigen::SparseMatrix<double> L(n, n);
    L.setFromTriplets(entries.begin(), entries.end());
    clock.lap("refine: assemble");
    if (!isotropic_analysed_) isotropic_solver_.analyze_pattern(L), isotropic_analysed_ = true;
    isotropic_solver_.refactor(L);
    const Eigen::MatrixXd x = isotropic_solver_.solve(b);
    clock.lap("refine: factor and solve");
    return x - uv;
  }

  RowMatrixX2d full_direction(const ProxyBlocks& blocks, const RowMatrixX2d& uv, Stopwatch& clock) {
    const int n = graph_.vertex_count;
    if (!analysed_) build_full_pattern();
    double* val = A_.valuePtr();
    Eigen::VectorXd rhs = blocks.rhs;
    for (int v = 0; v < n; ++v) {
      const double prox = proximal(blocks, v);
      const auto& vb = blocks.vertex[v];
      val[vpos_[4 * v + 0]] = vb[0] + prox;
      val[vpos_[4 * v + 1]] = vb[1];
      val[vpos_[4 * v + 2]] = vb[1];
      val[vpos_[4 * v + 3]] = vb[2] + prox;
      rhs[2 * v] += prox * uv(v, 0);
      rhs[2 * v + 1] += prox * uv(v, 1);
    }
    for (int e = 0; e < graph_.edge_count(); ++e) {
      const auto& eb = blocks.edge[e];
      const double blk[4] = {eb[0], eb[1], eb[1], eb[2]};
      for (int q = 0; q < 4; ++q) {
        val[epos_[8 * e + q]] = blk[q];
        val[epos_[8 * e + 4 + q]] = blk[q];
      }
    }
    clock.lap("refine: assemble");
    if (!analysed_) solver_.analyze_pattern(A_), analysed_ = true;
    solver_.refactor(A_);
    const Eigen::VectorXd x = solver_.solve(rhs).col(0);
    clock.lap("refine: factor and solve");
    RowMatrixX2d d(n, 2);
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 2; ++c) d(v, c) = x[2 * v + c] - uv(v, c);
    return d;
  }

  // The pattern of the 2n x 2n matrix, and the position in its compressed storage of every entry of every vertex
  // block (vpos_, 4 per vertex) and edge block (epos_, 4 for (a, b) then 4 for (b, a) per edge).
  void build_full_pattern() {
    const int n = graph_.vertex_count, edges = graph_.edge_count();
    std::vector<Eigen::Triplet<double>> pattern;
    pattern.reserve(4 * (static_cast<size_t>(n) + 2 * static_cast<size_t>(edges)));
    for (int v = 0; v < n; ++v)
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) pattern.emplace_back(2 * v + r, 2 * v + c, 1.0);
    for (int e = 0; e < edges; ++e) {
      const auto [va, vb] = graph_.edge_vertices[e];
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) {
          pattern.emplace_back(2 * va + r, 2 * vb + c, 1.0);
          pattern.emplace_back(2 * vb + c, 2 * va + r, 1.0);
        }
    }
    A_.resize(2 * n, 2 * n);
    A_.setFromTriplets(pattern.begin(), pattern.end());
    A_.makeCompressed();
    auto position = [&](int row, int col) {
      const int* begin = A_.innerIndexPtr() + A_.outerIndexPtr()[col];
      const int* end = A_.innerIndexPtr() + A_.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(begin, end, row) - A_.innerIndexPtr());
    };
    vpos_.assign(4 * static_cast<size_t>(n), 0);
    epos_.assign(8 * static_cast<size_t>(edges), 0);
    for (int v = 0; v < n; ++v)
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) vpos_[4 * v + 2 * r + c] = position(2 * v + r, 2 * v + c);
    for (int e = 0; e < edges; ++e) {
      const auto [va, vb] = graph_.edge_vertices[e];
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) {
          epos_[8 * e + 2 * r + c] = position(2 * va + r, 2 * vb + c);
          epos_[8 * e + 4 + 2 * r + c] = position(2 * vb + c, 2 * va + r);
        }
    }
  }

  const SurfaceGraph& graph_;
  const double mu_;                  // the proximal weight per unit vertex area
  std::vector<double> vertex_area_;  // a third of the 3D area of each adjacent triangle
  SparseSolver solver_, isotropic_solver_;
  bool analysed_ = false, isotropic_analysed_ = false;
  Eigen::SparseMatrix<double> A_;  // the full proxy, its pattern built once
  std::vector<int> vpos_, epos_;
};

// The outcome of a backtracking line search along d.
struct LineStep {
  bool accepted = false;
  bool crossed = false;    // a longer step was refused because the boundary crossed itself there
  double flip_free = 0.0;  // the largest step before a triangle turns over (max_flip_free_step)
  double length = 0.0;     // the step taken (a fraction of d)
  double energy = 0.0;     // the energy sum at uv + length d
  RowMatrixX2d uv;
};

// Starts at 0.9 times the largest step before any triangle's orientation reverses (at most a full step) and halves
// it until the energy decreases and, with prevent_overlap, the boundary stays a simple polygon.
LineStep line_search(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& loop,
                     const RowMatrixX2d& uv, const RowMatrixX2d& d, double energy, double beta, bool prevent_overlap) {
  LineStep s;
  s.energy = energy;
  s.flip_free = max_flip_free_step(F, uv, d);
  double step = std::min(1.0, 0.9 * s.flip_free);
  for (int halving = 0; halving < 40 && step > 1e-12; ++halving, step *= 0.5) {
    s.uv = uv + step * d;
    s.energy = energy_sum(fr, F, s.uv, beta);
    if (!(s.energy < energy)) continue;
    if (prevent_overlap && boundary_self_intersects(s.uv, loop)) {
      s.crossed = true;
      continue;
    }
    s.accepted = true;
    break;
  }
  s.length = step;
  return s;
}

// The chart with a scaffold (SCAF, Jiang et al. 2017): the ring between its boundary and a circle of points around
// it, triangulated afresh from the current map, each ring triangle measured against its own present shape. A step
// that flips no triangle of either keeps the boundary from crossing itself, and the proxy's direction sees the
// boundary's other parts coming: the overlap test alone refuses whole steps, so a boundary pressed against itself
// (many holes linked into one long boundary) stalls the refinement. The ring's triangles weigh the same each, together
// kScaffoldWeight of the chart's area (weighted by their areas, the slivers where the boundary presses on itself
// would weigh nothing, and the direction would run the boundary into itself).
struct Scaffolded {
  RowMatrixX3i F;      // the chart's faces, then the ring's
  Frames fr;           // the chart's frames, then the ring's with their weighted areas
  SurfaceGraph graph;  // of F
  RowMatrixX2d uv;     // the chart's map, then the circle's points
};

constexpr double kScaffoldWeight = 1e-2;
constexpr double kScaffoldMargin = 0.25;  // the circle's radius: 1.25 times half the map's bounding box diagonal
constexpr int kScaffoldCirclePoints = 32;

Scaffolded scaffolded(const Frames& chart, const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& loop,
                      const RowMatrixX2d& uv) {
  const Eigen::Index n = uv.rows(), m = static_cast<Eigen::Index>(loop.size());
  RowMatrixX2d polygon(m, 2);
  for (Eigen::Index k = 0; k < m; ++k) polygon.row(k) = uv.row(loop[k]);
  const PolygonSurround ring = triangulate_surround(polygon, kScaffoldMargin, kScaffoldCirclePoints);
  Scaffolded s;
  s.uv.resize(n + ring.circle.rows(), 2);
  s.uv.topRows(n) = uv;
  s.uv.bottomRows(ring.circle.rows()) = ring.circle;
  const Eigen::Index r = ring.faces.rows();
  s.F.resize(F.rows() + r, 3);
  s.F.topRows(F.rows()) = F;
  for (Eigen::Index f = 0; f < r; ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = ring.faces(f, k);
      s.F(F.rows() + f, k) = v < m ? loop[v] : static_cast<int>(n + v - m);
    }
  RowMatrixX3d flat = RowMatrixX3d::Zero(s.uv.rows(), 3);
  flat.leftCols(2) = s.uv;
  const Frames ring_frames = local_frames(flat, s.F.bottomRows(r));
  const double weight = kScaffoldWeight * chart.total_area / std::max<double>(static_cast<double>(r), 1.0);
  s.fr = chart;
  for (size_t t = 0; t < ring_frames.area.size(); ++t) {
    s.fr.area.push_back(ring_frames.area[t] > 0.0 ? weight : 0.0);
    s.fr.g.push_back(ring_frames.g[t]);
  }
  s.fr.total_area += weight * static_cast<double>(r);
  s.graph = build_surface_graph(flat, s.F);
  return s;
}

// The scaffold of the iterations after the boundary first refused a step: triangulated when first needed and again
// whenever one of its triangles held a step back (then the boundary can slide along itself); kept otherwise, with its
// pattern's analysis (SCAF triangulates it every iteration: a new symbolic analysis each time).
class Scaffold {
 public:
  void engage() { engaged_ = true; }
  bool engaged() const { return engaged_; }
  // The chart with its ring for this iteration, or null (not engaged, or the ring cannot be built: a boundary that
  // touches itself within rounding). `fresh()` says whether it was triangulated now.
  const Scaffolded* prepare(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& loop,
                            const RowMatrixX2d& uv, Stopwatch& clock) {
    fresh_ = false;
    if (!engaged_ || failed_) return nullptr;
    if (!ring_ || due_) {
      solver_.reset();
      ring_.reset();
      try {
        ring_ = scaffolded(fr, F, loop, uv);
        solver_.emplace(ring_->fr, ring_->F, ring_->graph);
        fresh_ = true;
        due_ = false;
      } catch (const std::invalid_argument&) {
        failed_ = true;
      }
      clock.lap("refine: scaffold");
    }
    return ring_ ? &*ring_ : nullptr;
  }
  bool fresh() const { return fresh_; }
  ProxySolver& solver() { return *solver_; }
  // After the line search along d from the ring's map (its first `chart_faces` faces the chart's): the ring is due
  // again if the step was refused or a ring triangle is what bounded it (the search's flip-free bound is the least
  // over chart and ring); an accepted step moves the ring's points.
  void after_step(LineStep& step, Eigen::Index chart_faces, const RowMatrixX2d& d) {
    if (!step.accepted) {
      due_ = true;
      return;
    }
    const Eigen::Ref<const RowMatrixX3i> ring_faces = ring_->F.bottomRows(ring_->F.rows() - chart_faces);
    due_ = step.crossed || (step.length < 1.0 && max_flip_free_step(ring_faces, ring_->uv, d) <= step.flip_free);
    ring_->uv = std::move(step.uv);
  }

 private:
  bool engaged_ = false, failed_ = false, due_ = false, fresh_ = false;
  std::optional<Scaffolded> ring_;
  std::optional<ProxySolver> solver_;  // of the ring's pattern
};

// After an accepted step that lowered the energy by the fraction `decrease`, and by the fraction `progress` of its
// excess over the isometric bound (4 per unit area, which every triangle's energy is at least), to the mean
// `mean_energy`, with a step of `step_length` times the proxy's direction: why the refinement stops, if it does.
// Convergence is judged by the progress, averaged over the last kWindow steps of the full proxy: a chart far above the
// bound that still gains a steady small fraction of its energy per step (0.1% of 5.1 is 0.5% of what is left above
// 4) is still descending, and one step held back (by a ring triangle the next ring no longer has, or a collapse the
// re-weighting relieves) among steady gains is no stall.
constexpr int kWindow = 3;
struct RecentGains {
  std::array<double, kWindow> last{};
  int steps = 0;
  double mean() const {
    const int k = std::min(steps, kWindow);
    double sum = 0.0;
    for (int i = 0; i < k; ++i) sum += last[static_cast<size_t>(i)];
    return k > 0 ? sum / k : 0.0;
  }
};

std::optional<RefineStop> stop_after_step(double decrease, double progress, double mean_energy, double step_length,
                                          bool& isotropic, RecentGains& recent, const RefineOptions& options) {
  if (isotropic) {
    if (mean_energy <= options.target_energy) return RefineStop::target_reached;
    // the isotropic proxy cannot follow strong anisotropy: once an iteration removes less than a fifth of the
    // energy, the full proxy takes over (from a start jammed against itself, the first isotropic steps are what
    // free it)
    constexpr double kIsotropicGain = 0.2;
    if (decrease < kIsotropicGain) isotropic = false;
    return std::nullopt;
  }
  // A small gain from full steps means converged; from steps the flip barrier or the boundary cut short, the map is
  // pressed against a collapse or against itself and the next iterations (each re-weighted) still move it, unless
  // nothing moves at all.
  recent.last[static_cast<size_t>(recent.steps % kWindow)] = progress;
  ++recent.steps;
  const double gain = recent.mean();
  if (gain < options.tolerance && (step_length >= 0.5 || gain < 1e-3 * options.tolerance))
    return step_length >= 0.5 ? RefineStop::converged : RefineStop::stalled_against_barrier;
  if (mean_energy <= options.target_energy) return RefineStop::target_reached;
  return std::nullopt;
}

}  // namespace

RefineResult refine_symmetric_dirichlet(const Eigen::Ref<const RowMatrixX3d>& V,
                                        const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                        const std::vector<int>& loop, const Eigen::Ref<const RowMatrixX2d>& uv_in,
                                        const RefineOptions& options) {
  const Frames fr = local_frames(V, F);
  if (!(fr.total_area > 0.0)) throw std::invalid_argument("the chart has zero area");

  RefineResult out;
  Stopwatch clock(out.timings);
  RowMatrixX2d uv = area_scaled(fr, F, uv_in);
  const double beta = options.conformal_weight;
  double energy = energy_sum(fr, F, uv, beta);
  out.initial_energy = energy / fr.total_area;
  if (out.initial_energy <= options.target_energy) {  // already good enough: no factorization at all
    out.stop = RefineStop::target_reached;
    out.energy = out.initial_energy;
    out.uv = std::move(uv);
    return out;
  }

  // SLIM's isotropic proxy is used first, while iterations make large gains (it is as good as the full one while the
  // map is far from the optimum); then the full proxy takes over.
  ProxySolver solver(fr, F, graph);
  ProxyBlocks blocks;
  bool isotropic = options.isotropic_first;
  RecentGains recent;  // the full proxy's last steps' progress (stop_after_step)
  Scaffold scaffold;   // engaged once the boundary has refused a step by crossing itself
  out.stop = RefineStop::max_iterations;
  clock.lap("refine: setup");
  for (int it = 0; it < options.max_iterations; ++it) {
    const double span = options.progress_to - options.progress_from;
    report_progress(options.progress, options.progress_from + span * it / std::max(options.max_iterations, 1),
                    "refining");
    // the problem this iteration solves: the chart alone, or with its scaffold (the chart's vertices first)
    const Scaffolded* s = scaffold.prepare(fr, F, loop, uv, clock);
    const Frames& pfr = s ? s->fr : fr;
    const Eigen::Ref<const RowMatrixX3i> pF = s ? Eigen::Ref<const RowMatrixX3i>(s->F) : F;
    const SurfaceGraph& pgraph = s ? s->graph : graph;
    const RowMatrixX2d& puv = s ? s->uv : uv;
    const double penergy = s ? energy_sum(pfr, pF, puv, beta) : energy;
    assemble_proxy(pfr, pF, pgraph, puv, beta, isotropic, blocks);
    const RowMatrixX2d d = (s ? scaffold.solver() : solver).direction(blocks, puv, isotropic, clock);
    if (!d.allFinite()) {
      out.stop = RefineStop::proxy_solve_failed;
      break;
    }
    LineStep step = line_search(pfr, pF, loop, puv, d, penergy, beta, options.prevent_overlap);
    clock.lap("refine: line search");
    const bool fresh = scaffold.fresh();
    if (s) scaffold.after_step(step, F.rows(), d);
    if (step.crossed && !scaffold.engaged()) {
      scaffold.engage();
      if (!step.accepted) continue;
    }
    if (!step.accepted && s && !fresh) continue;  // a ring triangulated afresh may let it through
    if (!step.accepted && isotropic) {            // the full proxy may still find a way down
      isotropic = false;
      continue;
    }
    if (!step.accepted) {
      out.stop = RefineStop::line_search_stalled;
      break;
    }
    const double decrease = (penergy - step.energy) / penergy;
    const double excess = penergy - 4.0 * pfr.total_area;
    const double progress = excess > 0.0 ? (penergy - step.energy) / excess : 0.0;
    uv = s ? s->uv.topRows(uv.rows()) : std::move(step.uv);
    energy = s ? energy_sum(fr, F, uv, beta) : step.energy;
    out.iterations = it + 1;
    if (isotropic) ++out.isotropic_iterations;
    if (const auto stop =
            stop_after_step(decrease, progress, energy / fr.total_area, step.length, isotropic, recent, options)) {
      out.stop = *stop;
      break;
    }
  }
  out.energy = energy / fr.total_area;
  out.uv = std::move(uv);
  return out;
}

}  // namespace genusmap
