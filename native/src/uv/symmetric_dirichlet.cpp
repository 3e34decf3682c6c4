#include "genusmap/uv/symmetric_dirichlet.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "genusmap/common/stopwatch.h"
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

}  // namespace

RefineResult refine_symmetric_dirichlet(const Eigen::Ref<const RowMatrixX3d>& V,
                                        const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                        const std::vector<int>& loop, const Eigen::Ref<const RowMatrixX2d>& uv_in,
                                        const RefineOptions& options) {
  const int n = graph.vertex_count;
  const Eigen::Index m = F.rows();
  const Frames fr = local_frames(V, F);
  if (!(fr.total_area > 0.0)) throw std::invalid_argument("the chart has zero area");

  RefineResult out;
  Stopwatch clock(out.timings);
  // Start at the scale where UV area = 3D area (the symmetric Dirichlet energy is not scale invariant).
  double uv_area = 0.0;
  for (Eigen::Index t = 0; t < m; ++t) {
    const double d = uv_det(F, uv_in, t);
    if (!(d > 0.0))
      throw std::invalid_argument("the initial map flips triangle " + std::to_string(t) + " of the chart");
    uv_area += 0.5 * d;
  }
  RowMatrixX2d uv = uv_in * std::sqrt(fr.total_area / uv_area);
  const double beta = options.conformal_weight;
  double energy = energy_sum(fr, F, uv, beta);
  out.initial_energy = energy / fr.total_area;
  if (out.initial_energy <= options.target_energy) {  // already good enough: no factorization at all
    out.converged = true;
    out.stop = "target reached";
    out.energy = out.initial_energy;
    out.uv = std::move(uv);
    return out;
  }

  // Pattern of the 2n x 2n proxy matrix, unknowns interleaved (u_0, v_0, u_1, ...): one 2x2 block per vertex and
  // per edge (both orientations). Positions of every block entry in the compressed storage are found once, when the
  // full proxy is first used.
  constexpr int bs = 2;
  const int E = graph.edge_count();
  const int bb = bs * bs;
  Eigen::SparseMatrix<double> A(bs * n, bs * n);
  std::vector<int> vpos, epos;
  auto build_full_pattern = [&]() {
    std::vector<Eigen::Triplet<double>> pattern;
    pattern.reserve(static_cast<size_t>(bb) * (static_cast<size_t>(n) + 2 * static_cast<size_t>(E)));
    for (int v = 0; v < n; ++v)
      for (int r = 0; r < bs; ++r)
        for (int c = 0; c < bs; ++c) pattern.emplace_back(bs * v + r, bs * v + c, 1.0);
    for (int e = 0; e < E; ++e) {
      const auto [va, vb] = graph.edge_vertices[e];
      for (int r = 0; r < bs; ++r)
        for (int c = 0; c < bs; ++c) {
          pattern.emplace_back(bs * va + r, bs * vb + c, 1.0);
          pattern.emplace_back(bs * vb + c, bs * va + r, 1.0);
        }
    }
    A.setFromTriplets(pattern.begin(), pattern.end());
    A.makeCompressed();
    auto position = [&](int row, int col) {
      const int* begin = A.innerIndexPtr() + A.outerIndexPtr()[col];
      const int* end = A.innerIndexPtr() + A.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(begin, end, row) - A.innerIndexPtr());
    };
    vpos.assign(static_cast<size_t>(bb) * n, 0);
    epos.assign(2 * static_cast<size_t>(bb) * E, 0);
    for (int v = 0; v < n; ++v)
      for (int r = 0; r < bs; ++r)
        for (int c = 0; c < bs; ++c) vpos[bb * v + bs * r + c] = position(bs * v + r, bs * v + c);
    for (int e = 0; e < E; ++e) {
      const auto [va, vb] = graph.edge_vertices[e];
      for (int r = 0; r < bs; ++r)
        for (int c = 0; c < bs; ++c) {
          epos[2 * bb * e + bs * r + c] = position(bs * va + r, bs * vb + c);
          epos[2 * bb * e + bb + bs * r + c] = position(bs * vb + c, bs * va + r);
        }
    }
  };
  // The full proxy couples u and v (2n x 2n); SLIM's isotropic proxy, W = w I with w^2 the mean of the two weights,
  // decouples them into one n x n system with the Laplacian's pattern and two right-hand sides: about a third of
  // the cost per iteration, and as good as the full one while the map is far from the optimum. It is used first,
  // while iterations make large gains; then the full proxy takes over. Each system's pattern is analysed once, when
  // first needed.
  SparseSolver solver, isotropic_solver;
  bool analysed = false, isotropic_analysed = false;
  bool isotropic = options.isotropic_first;
  std::vector<Eigen::Triplet<double>> lap;
  Eigen::SparseMatrix<double> L(n, n);
  // A small proximal term mu m_i |x_i - x_i^k|^2 removes the translations from the proxy's null space.
  std::vector<double> vertex_area(static_cast<size_t>(n), 0.0);
  for (Eigen::Index t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) vertex_area[F(t, k)] += fr.area[t] / 3.0;

  std::vector<std::array<double, 3>> vblock(static_cast<size_t>(n)), eblock(static_cast<size_t>(E));
  Eigen::VectorXd rhs(bs * n);
  auto rhs_at = [&](int v, int c) -> double& { return rhs[2 * v + c]; };
  RowMatrixX2d d(n, 2);
  out.stop = "max_iterations";
  clock.lap("refine: setup");
  for (int it = 0; it < options.max_iterations; ++it) {
    const double span = options.progress_to - options.progress_from;
    report_progress(options.progress, options.progress_from + span * it / std::max(options.max_iterations, 1),
                    "refining");
    std::fill(vblock.begin(), vblock.end(), std::array<double, 3>{0, 0, 0});
    std::fill(eblock.begin(), eblock.end(), std::array<double, 3>{0, 0, 0});
    rhs.setZero();
    for (Eigen::Index t = 0; t < m; ++t) {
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
      const double m00 = p.m00, m01 = p.m01, m11 = p.m11;
      const double mr00 = p.mr00, mr01 = p.mr01, mr10 = p.mr10, mr11 = p.mr11;
      const auto& g = fr.g[t];
      for (int k = 0; k < 3; ++k) {
        const int vk = F(t, k);
        const double gk0 = g[0][k], gk1 = g[1][k];
        rhs_at(vk, 0) += At * (mr00 * gk0 + mr01 * gk1);
        rhs_at(vk, 1) += At * (mr10 * gk0 + mr11 * gk1);
        const double kkk = At * (gk0 * gk0 + gk1 * gk1);
        vblock[vk][0] += kkk * m00;
        vblock[vk][1] += kkk * m01;
        vblock[vk][2] += kkk * m11;
        // side k joins corners k and k+1
        const int l = (k + 1) % 3;
        const double kkl = At * (gk0 * g[0][l] + gk1 * g[1][l]);
        auto& eb = eblock[graph.face_edges[t][k]];
        eb[0] += kkl * m00;
        eb[1] += kkl * m01;
        eb[2] += kkl * m11;
      }
    }
    const double mu = proximal_weight(fr);
    // at least 1e-12 of the vertex's own diagonal, so the factorization stays numerically definite next to
    // collapsed triangles (weights ~ s^-3)
    auto proximal = [&](int v) {
      return std::max(mu * vertex_area[v], 1e-12 * (vblock[v][0] + vblock[v][2])) + 1e-300;
    };
    if (isotropic) {
      lap.clear();
      Eigen::MatrixXd b(n, 2);
      for (int v = 0; v < n; ++v) {
        const double prox = proximal(v);
        lap.emplace_back(v, v, vblock[v][0] + prox);
        b(v, 0) = rhs_at(v, 0) + prox * uv(v, 0);
        b(v, 1) = rhs_at(v, 1) + prox * uv(v, 1);
      }
      for (int e = 0; e < E; ++e) {
        const auto [va, vb] = graph.edge_vertices[e];
        lap.emplace_back(va, vb, eblock[e][0]);
        lap.emplace_back(vb, va, eblock[e][0]);
      }
      L.setFromTriplets(lap.begin(), lap.end());
      clock.lap("refine: assemble");
      if (!isotropic_analysed) isotropic_solver.analyze_pattern(L), isotropic_analysed = true;
      isotropic_solver.refactor(L);
      const Eigen::MatrixXd x = isotropic_solver.solve(b);
      clock.lap("refine: factor and solve");
      d = x - uv;
    } else {
      if (!analysed) build_full_pattern();
      double* val = A.valuePtr();
      for (int v = 0; v < n; ++v) {
        const double prox = proximal(v);
        val[vpos[4 * v + 0]] = vblock[v][0] + prox;
        val[vpos[4 * v + 1]] = vblock[v][1];
        val[vpos[4 * v + 2]] = vblock[v][1];
        val[vpos[4 * v + 3]] = vblock[v][2] + prox;
        rhs_at(v, 0) += prox * uv(v, 0);
        rhs_at(v, 1) += prox * uv(v, 1);
      }
      for (int e = 0; e < E; ++e) {
        const auto& eb = eblock[e];
        const double blk[4] = {eb[0], eb[1], eb[1], eb[2]};
        for (int q = 0; q < bb; ++q) {
          val[epos[2 * bb * e + q]] = blk[q];
          val[epos[2 * bb * e + bb + q]] = blk[q];
        }
      }
      clock.lap("refine: assemble");
      if (!analysed) solver.analyze_pattern(A), analysed = true;
      solver.refactor(A);
      const Eigen::VectorXd x = solver.solve(rhs).col(0);
      clock.lap("refine: factor and solve");
      for (int v = 0; v < n; ++v)
        for (int c = 0; c < 2; ++c) d(v, c) = x[2 * v + c] - uv(v, c);
    }
    if (!d.allFinite()) {
      out.stop = "the proxy solve failed";
      break;
    }
    double step = std::min(1.0, 0.9 * max_flip_free_step(F, uv, d));
    bool accepted = false;
    double candidate_energy = energy;
    RowMatrixX2d candidate;
    for (int halving = 0; halving < 40 && step > 1e-12; ++halving, step *= 0.5) {
      candidate = uv + step * d;
      candidate_energy = energy_sum(fr, F, candidate, beta);
      if (!(candidate_energy < energy)) continue;
      if (options.prevent_overlap && boundary_self_intersects(candidate, loop)) continue;
      accepted = true;
      break;
    }
    clock.lap("refine: line search");
    if (!accepted && isotropic) {  // the full proxy may still find a way down
      isotropic = false;
      continue;
    }
    if (!accepted) {
      out.stop = "line search stalled";
      break;
    }
    const double decrease = (energy - candidate_energy) / energy;
    uv = std::move(candidate);
    energy = candidate_energy;
    out.iterations = it + 1;
    if (isotropic) {
      ++out.isotropic_iterations;
      if (energy / fr.total_area <= options.target_energy) {
        out.converged = true;
        out.stop = "target reached";
        break;
      }
      // the isotropic proxy cannot follow strong anisotropy: once an iteration removes less than a fifth of the
      // energy, the full proxy takes over (from a start jammed against itself, the first isotropic steps are what
      // frees it: messy/polygon_mesh ends at 6.9 instead of 1135)
      constexpr double kIsotropicGain = 0.2;
      if (decrease < kIsotropicGain) isotropic = false;
      continue;
    }
    // A small gain from a full step means converged; from a step the flip barrier or the boundary cut short, the
    // map is pressed against a collapse or against itself and the next iterations (each re-weighted) still move
    // it, unless nothing moves at all.
    if (decrease < options.tolerance && (step >= 0.5 || decrease < 1e-3 * options.tolerance)) {
      out.converged = true;
      out.stop = step >= 0.5 ? "converged" : "stalled against the flip barrier or the boundary";
      break;
    }
    if (energy / fr.total_area <= options.target_energy) {
      out.converged = true;
      out.stop = "target reached";
      break;
    }
  }
  out.energy = energy / fr.total_area;
  out.uv = std::move(uv);
  return out;
}

}  // namespace genusmap
