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

namespace genusmap {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Per triangle: area and the coefficients of the gradient operator in the triangle's own frame, so that column c of
// the Jacobian is J[:, c] = sum_k g[c][k] uv(F(t, k)).
struct Frames {
  std::vector<double> area;
  std::vector<std::array<std::array<double, 3>, 2>> g;
  double total_area = 0.0;
};

Frames local_frames(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  const Eigen::Index m = F.rows();
  Frames fr;
  fr.area.assign(static_cast<size_t>(m), 0.0);
  fr.g.assign(static_cast<size_t>(m), {});
  for (Eigen::Index t = 0; t < m; ++t) {
    const Eigen::Vector3d p0 = V.row(F(t, 0)), e1 = Eigen::Vector3d(V.row(F(t, 1))) - p0,
                          e2 = Eigen::Vector3d(V.row(F(t, 2))) - p0;
    fr.area[t] = 0.5 * e1.cross(e2).norm();
    fr.total_area += fr.area[t];
  }
  const double tiny = 1e-12 * fr.total_area / std::max<Eigen::Index>(m, 1);
  for (Eigen::Index t = 0; t < m; ++t) {
    if (!(fr.area[t] > tiny)) {
      fr.area[t] = 0.0;  // a zero-area 3D triangle has no Jacobian: it only has to keep its orientation
      continue;
    }
    const Eigen::Vector3d p0 = V.row(F(t, 0)), e1 = Eigen::Vector3d(V.row(F(t, 1))) - p0,
                          e2 = Eigen::Vector3d(V.row(F(t, 2))) - p0;
    const double l1 = e1.norm(), x2 = e2.dot(e1) / l1, y2 = 2.0 * fr.area[t] / l1;
    // X = [[l1, x2], [0, y2]] holds the edge vectors in the frame; J = [uv1 - uv0, uv2 - uv0] X^-1
    const double i00 = 1.0 / l1, i01 = -x2 / (l1 * y2), i11 = 1.0 / y2;
    fr.g[t][0] = {-i00, i00, 0.0};
    fr.g[t][1] = {-(i01 + i11), i01, i11};
  }
  return fr;
}

// Jacobian (a b; c d) of triangle t.
inline std::array<double, 4> jacobian(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F,
                                      const RowMatrixX2d& uv, Eigen::Index t) {
  std::array<double, 4> J = {0, 0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const double u = uv(F(t, k), 0), v = uv(F(t, k), 1);
    J[0] += fr.g[t][0][k] * u;
    J[1] += fr.g[t][1][k] * u;
    J[2] += fr.g[t][0][k] * v;
    J[3] += fr.g[t][1][k] * v;
  }
  return J;
}

inline double uv_det(const Eigen::Ref<const RowMatrixX3i>& F, const Eigen::Ref<const RowMatrixX2d>& uv, Eigen::Index t) {
  const auto p0 = uv.row(F(t, 0)), p1 = uv.row(F(t, 1)), p2 = uv.row(F(t, 2));
  return (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p1[1] - p0[1]) * (p2[0] - p0[0]);
}

double energy_sum(const Frames& fr, const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv, double beta) {
  double e = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (fr.area[t] == 0.0) {
      if (!(uv_det(F, uv, t) > 0.0)) return kInf;
      continue;
    }
    const auto J = jacobian(fr, F, uv, t);
    const double det = J[0] * J[3] - J[1] * J[2];
    if (!(det > 0.0)) return kInf;
    const double fro = J[0] * J[0] + J[1] * J[1] + J[2] * J[2] + J[3] * J[3];
    e += fr.area[t] * (fro * (1.0 + 1.0 / (det * det)) + beta * (fro / det - 2.0));
  }
  return e;
}

// The largest t in (0, inf] such that no triangle's UV orientation reverses on uv + s d for s in [0, t).
double max_flip_free_step(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv, const RowMatrixX2d& d) {
  double best = kInf;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int i0 = F(t, 0), i1 = F(t, 1), i2 = F(t, 2);
    const double ex1 = uv(i1, 0) - uv(i0, 0), ey1 = uv(i1, 1) - uv(i0, 1);
    const double ex2 = uv(i2, 0) - uv(i0, 0), ey2 = uv(i2, 1) - uv(i0, 1);
    const double dx1 = d(i1, 0) - d(i0, 0), dy1 = d(i1, 1) - d(i0, 1);
    const double dx2 = d(i2, 0) - d(i0, 0), dy2 = d(i2, 1) - d(i0, 1);
    // det(t) = c + b t + a t^2
    const double a = dx1 * dy2 - dy1 * dx2;
    const double b = ex1 * dy2 - ey1 * dx2 + dx1 * ey2 - dy1 * ex2;
    const double c = ex1 * ey2 - ey1 * ex2;
    double root = kInf;
    if (std::abs(a) <= 1e-14 * (std::abs(b) + std::abs(c))) {
      if (b < 0.0) root = -c / b;
    } else {
      const double disc = b * b - 4.0 * a * c;
      if (disc >= 0.0) {
        const double sq = std::sqrt(disc);
        // numerically stable pair of roots
        const double q = -0.5 * (b + (b >= 0.0 ? sq : -sq));
        const double r1 = q / a, r2 = q != 0.0 ? c / q : kInf;
        for (double r : {r1, r2})
          if (r > 0.0) root = std::min(root, r);
      }
    }
    best = std::min(best, root);
  }
  return best;
}

}  // namespace

double symmetric_dirichlet_energy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                  const Eigen::Ref<const RowMatrixX2d>& uv) {
  const Frames fr = local_frames(V, F);
  const RowMatrixX2d copy = uv;
  return fr.total_area > 0.0 ? energy_sum(fr, F, copy, 0.0) / fr.total_area : kInf;
}

RefineResult refine_symmetric_dirichlet(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                        const SurfaceGraph& graph, const std::vector<int>& loop,
                                        const Eigen::Ref<const RowMatrixX2d>& uv_in, const RefineOptions& options) {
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

  // Pattern of the proxy matrix: with the full SLIM weights 2n x 2n, unknowns interleaved (u_0, v_0, u_1, ...), one
  // 2x2 block per vertex and per edge (both orientations); with the isotropic proxy n x n, solved for u and v at once.
  // Positions of every block entry in the compressed storage are found once.
  const int bs = options.isotropic_proxy ? 1 : 2;
  const int E = graph.edge_count();
  Eigen::SparseMatrix<double> A(bs * n, bs * n);
  {
    std::vector<Eigen::Triplet<double>> pattern;
    pattern.reserve(static_cast<size_t>(bs * bs) * (static_cast<size_t>(n) + 2 * static_cast<size_t>(E)));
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
  }
  auto position = [&](int row, int col) {
    const int* begin = A.innerIndexPtr() + A.outerIndexPtr()[col];
    const int* end = A.innerIndexPtr() + A.outerIndexPtr()[col + 1];
    return static_cast<int>(std::lower_bound(begin, end, row) - A.innerIndexPtr());
  };
  const int bb = bs * bs;
  std::vector<int> vpos(static_cast<size_t>(bb) * n), epos(2 * static_cast<size_t>(bb) * E);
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
  SparseSolver solver;
  solver.analyze_pattern(A);

  // A small proximal term mu m_i |x_i - x_i^k|^2 removes the translations from the proxy's null space.
  std::vector<double> vertex_area(static_cast<size_t>(n), 0.0);
  for (Eigen::Index t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) vertex_area[F(t, k)] += fr.area[t] / 3.0;

  std::vector<std::array<double, 3>> vblock(static_cast<size_t>(n)), eblock(static_cast<size_t>(E));
  Eigen::MatrixXd rhs(bs * n, 2 / bs);
  auto rhs_at = [&](int v, int c) -> double& { return bs == 2 ? rhs(2 * v + c, 0) : rhs(v, c); };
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
      const auto J = jacobian(fr, F, uv, t);
      const double a = J[0], b = J[1], c = J[2], dd = J[3];
      const double Ee = 0.5 * (a + dd), Ff = 0.5 * (a - dd), G = 0.5 * (c + b), H = 0.5 * (c - b);
      const double Q = std::hypot(Ee, H), R = std::hypot(Ff, G);
      const double s1 = Q + R, s2 = std::max(Q - R, 1e-300);
      const double ta = std::atan2(G, Ff), tb = std::atan2(H, Ee);
      const double phi = 0.5 * (tb + ta);  // J = Rot(phi) diag(s1, s2) Rot(psi), closest rotation Rot(tb)
      // SLIM weights w_i^2 = (df/ds_i) / (2 (s_i - 1)). Symmetric Dirichlet alone: (1 + s)(1 + s^2) / s^3. The
      // conformal term beta (s1/s2 + s2/s1) adds beta (s_i^2 - s_j^2) / (s_i^2 s_j) to df/ds_i; where that makes the
      // weight negative or unbounded (s_i near 1) it is clamped, the line search on the true energy keeps descent.
      auto w2 = [beta](double si, double sj) {
        const double sd = (1.0 + si) * (1.0 + si * si) / (si * si * si);
        if (beta == 0.0) return sd;
        const double denominator = 2.0 * (si - 1.0);
        const double mips = beta * (si * si - sj * sj) / (si * si * sj);
        const double w = std::abs(denominator) > 1e-8 ? sd + mips / denominator : sd;
        return std::clamp(w, 1e-3 * sd, 1e3 * sd);
      };
      double w1 = w2(s1, s2), w22 = w2(s2, s1);
      if (bs == 1) w1 = w22 = 0.5 * (w1 + w22);  // isotropic proxy: W = mean weight times identity
      const double cu = std::cos(phi), su = std::sin(phi);
      // M = W^T W = U diag(w1, w2) U^T
      const double m00 = w1 * cu * cu + w22 * su * su, m11 = w1 * su * su + w22 * cu * cu,
                   m01 = (w1 - w22) * cu * su;
      const double cr = std::cos(tb), sr = std::sin(tb);  // R = [[cr, -sr], [sr, cr]]
      // M R
      const double mr00 = m00 * cr + m01 * sr, mr01 = -m00 * sr + m01 * cr;
      const double mr10 = m01 * cr + m11 * sr, mr11 = -m01 * sr + m11 * cr;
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
    double trace = 0.0;
    for (int v = 0; v < n; ++v) trace += vblock[v][0] + vblock[v][2];
    double total_vertex_area = 0.0;
    for (double x : vertex_area) total_vertex_area += x;
    const double mu = 1e-6 * trace / std::max(total_vertex_area, 1e-300);
    double* val = A.valuePtr();
    for (int v = 0; v < n; ++v) {
      const double prox = mu * vertex_area[v] + 1e-300;
      if (bs == 2) {
        val[vpos[4 * v + 0]] = vblock[v][0] + prox;
        val[vpos[4 * v + 1]] = vblock[v][1];
        val[vpos[4 * v + 2]] = vblock[v][1];
        val[vpos[4 * v + 3]] = vblock[v][2] + prox;
      } else {
        val[vpos[v]] = vblock[v][0] + prox;
      }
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
    solver.refactor(A);
    const Eigen::MatrixXd x = solver.solve(rhs);
    clock.lap("refine: factor and solve");
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 2; ++c) d(v, c) = (bs == 2 ? x(2 * v + c, 0) : x(v, c)) - uv(v, c);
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
    if (!accepted) {
      out.stop = "line search stalled";
      break;
    }
    const double decrease = (energy - candidate_energy) / energy;
    uv = std::move(candidate);
    energy = candidate_energy;
    out.iterations = it + 1;
    if (decrease < options.tolerance) {
      out.converged = true;
      out.stop = "converged";
      break;
    }
  }
  out.energy = energy / fr.total_area;
  out.uv = std::move(uv);
  return out;
}

}  // namespace genusmap
