#include "genusmap/uv/conformal_map.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/compressed_columns.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/uv_overlaps.h"

namespace genusmap {

RowMatrixX2d conformal_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                           const SurfaceGraph& graph, const std::vector<int>& loop) {
  const int n = graph.vertex_count;
  if (loop.size() < 3) throw std::invalid_argument("the conformal map needs a boundary loop of at least 3 vertices");
  // B: the boundary's lumped length per loop vertex, for both coordinates (the constraint x^T B x = 1).
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2 * n);
  double perimeter = 0.0;
  for (size_t s = 0; s < loop.size(); ++s) {
    const int i = loop[s], j = loop[(s + 1) % loop.size()];
    const double l = (V.row(i) - V.row(j)).norm();
    perimeter += l;
    for (int c = 0; c < 2; ++c) {
      b[2 * i + c] += 0.5 * l;
      b[2 * j + c] += 0.5 * l;
    }
  }
  if (!(perimeter > 0.0)) throw std::invalid_argument("the boundary loop has zero length");

  // Unknown x = (u_0, v_0, u_1, v_1, ...); E = x^T Q x with Q = 1/2 (L (x) I2) - M, M the symmetric form of the
  // boundary area 1/2 sum_{i->j} (u_i v_j - u_j v_i).
  // Exact cotangent weights: E_C is a sum of per-triangle conformal energies, each >= 0, so Q stays positive
  // semi-definite with obtuse (negative) weights. Clamping them, as the harmonic fields do, would change the energy.
  CotanOptions exact;
  exact.exact = true;
  const std::vector<double> w = cotan_edge_weights(V, F, graph, exact);
  std::vector<double> diagonal(static_cast<size_t>(n), 0.0);
  for (int e = 0; e < graph.edge_count(); ++e) {
    const auto [a, c] = graph.edge_vertices[e];
    diagonal[a] += 0.5 * w[e];
    diagonal[c] += 0.5 * w[e];
  }
  const int k = static_cast<int>(loop.size());
  std::vector<int> next_on_loop(static_cast<size_t>(n), -1), previous_on_loop(static_cast<size_t>(n), -1);
  for (int i = 0; i < k; ++i) {
    next_on_loop[loop[i]] = loop[(i + 1) % k];
    previous_on_loop[loop[(i + 1) % k]] = loop[i];
  }

  // Q is positive semi-definite with the translations as its null space, on which B is definite: Q + sigma B is
  // definite and has the same generalized eigenvectors (a shift by B, unlike one by the identity, which weighs every
  // interior vertex and bent the result on a 1.3M-face chart). sigma is a 1e-8 of the ratio of their scales. Only
  // Q + sigma B is stored (Q x is recovered as (Q + sigma B) x - sigma B x), straight into compressed columns: per
  // vertex v, column 2v + c has 1/2 (L (x) I2) in rows 2w + c of its neighbours w and the diagonal, and the boundary
  // area form -1/2 sum_{i->j} (u_i v_j - u_j v_i) puts -1/4 at (2 next(v) + 1, 2v) and +1/4 at (2 prev(v) + 1, 2v)
  // (c = 0), -1/4 at (2 prev(v), 2v + 1) and +1/4 at (2 next(v), 2v + 1) (c = 1).
  double trace_q = 0.0, trace_b = 0.0;
  for (int v = 0; v < n; ++v) trace_q += 2.0 * diagonal[v];
  for (int i = 0; i < 2 * n; ++i) trace_b += b[i];
  const double sigma = 1e-8 * trace_q / trace_b;
  Eigen::SparseMatrix<double> shifted(2 * n, 2 * n);
  shifted.resizeNonZeros(2 * (static_cast<Eigen::Index>(graph.vertex_edges.size()) + 3 * n));
  {
    int* outer = shifted.outerIndexPtr();
    int* inner = shifted.innerIndexPtr();
    double* value = shifted.valuePtr();
    std::vector<std::pair<int, double>> column;
    int written = 0;
    for (int v = 0; v < n; ++v)
      for (int c = 0; c < 2; ++c) {
        const int col = 2 * v + c;
        column.clear();
        column.emplace_back(col, diagonal[v] + sigma * b[col]);
        for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
          const int e = graph.vertex_edges[j];
          column.emplace_back(2 * graph.other_vertex(e, v) + c, -0.5 * w[e]);
        }
        if (next_on_loop[v] >= 0) {
          if (c == 0) {
            column.emplace_back(2 * next_on_loop[v] + 1, -0.25);
            column.emplace_back(2 * previous_on_loop[v] + 1, 0.25);
          } else {
            column.emplace_back(2 * previous_on_loop[v], -0.25);
            column.emplace_back(2 * next_on_loop[v], 0.25);
          }
        }
        outer[col] = written;
        append_column(column, inner, value, written);
      }
    outer[2 * n] = written;
    shifted.data().resize(written);
  }
  auto apply_Q = [&](const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
    Eigen::MatrixXd out = shifted * X;
    out.noalias() -= sigma * (b.asDiagonal() * X);
    return out;
  };
  SparseSolver solver;
  solver.factor(shifted);

  // Block inverse iteration with Rayleigh-Ritz: a block of 4 vectors, each step one 4-column solve, the translations
  // removed, then the smallest Ritz vectors of (Q, B) in the span of the new block, the current one and a momentum
  // one (below). The low spectrum is clustered (every holomorphic map has a near-zero conformal energy, and they come
  // in pairs, x and x turned by 90 degrees), so plain subspace iteration from a generic start is slow: 46 steps on
  // the 131k-face torus, the cap of 100 at 1.3M faces. The block therefore starts from boundary first flattening
  // (one factorization of the interior Laplacian, half the size of this one), a conformal map already within a few
  // percent of the lowest energy, and both its 90-degree turns, plus the projection onto the surface's principal
  // plane (both turns). It stops once the lowest Ritz value changes by < 1e-3 and its map is verified flip-free with
  // a simple boundary, or changes by < 1e-5, or after 100 steps.
  constexpr int kBlock = 4;
  auto remove_translations = [&](Eigen::MatrixXd& X) {
    double mass[2] = {0.0, 0.0};
    for (int v = 0; v < n; ++v) mass[0] += b[2 * v], mass[1] += b[2 * v + 1];
    for (Eigen::Index j = 0; j < X.cols(); ++j)
      for (int c = 0; c < 2; ++c) {
        double moment = 0.0;
        for (int v = 0; v < n; ++v) moment += b[2 * v + c] * X(2 * v + c, j);
        for (int v = 0; v < n; ++v) X(2 * v + c, j) -= moment / mass[c];
      }
  };
  Eigen::MatrixXd X(2 * n, kBlock);
  {
    const Eigen::RowVector3d mean = V.colwise().mean();
    const Eigen::MatrixXd centred = V.rowwise() - mean;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(centred.transpose() * centred);
    const Eigen::Vector3d e0 = axes.eigenvectors().col(2), e1 = axes.eigenvectors().col(1);
    std::uint64_t state = 0x9e3779b97f4a7c15ull;  // splitmix64: the same start on every run
    auto next_random = [&state]() {
      std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
      return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53 - 0.5;
    };
    RowMatrixX2d start;
    try {
      start = boundary_first_flattening(V, F, graph, loop);
    } catch (const std::runtime_error&) {  // e.g. an indefinite interior block: the generic start
    }
    const bool from_bff = start.rows() == n && start.allFinite();
    for (int v = 0; v < n; ++v) {
      const double p = centred.row(v).dot(e0), q = centred.row(v).dot(e1);
      X(2 * v, 0) = p, X(2 * v + 1, 0) = q;
      X(2 * v, 1) = -q, X(2 * v + 1, 1) = p;
      if (from_bff) {
        X(2 * v, 2) = start(v, 0), X(2 * v + 1, 2) = start(v, 1);
        X(2 * v, 3) = -start(v, 1), X(2 * v + 1, 3) = start(v, 0);
      } else {
        for (int j = 2; j < kBlock; ++j) X(2 * v, j) = next_random(), X(2 * v + 1, j) = next_random();
      }
    }
    remove_translations(X);  // X enters the Ritz space too, where a translation would be a zero-energy map
  }
  constexpr int kMaxIterations = 100;
  constexpr double kTolerance = 1e-5;           // relative change of the lowest Ritz value: converged
  constexpr double kBijectiveTolerance = 1e-3;  // ... and enough once its map is verified bijective
  double lambda = std::numeric_limits<double>::infinity();
  // The map of x, verified bijective (is_bijective_disk_map). (x and -x, a half turn, are equally good; a mirror
  // image would have a large conformal energy.)
  RowMatrixX2d trial(n, 2);
  auto bijective = [&](const Eigen::VectorXd& x) {
    for (int v = 0; v < n; ++v) trial.row(v) << x[2 * v], x[2 * v + 1];
    return is_bijective_disk_map(F, trial, loop);
  };
  // Rayleigh-Ritz over the new block Y = (Q + sigma B)^-1 B X, the current block X and the momentum P (LOBPCG: the
  // last step's change of X along Y and the older P; the three blocks converge in far fewer steps than Y's alone
  // where the spectrum is clustered; 1.3M faces: 27 steps -> 8). The small pencil is built from the blocks directly (B
  // only has boundary entries, and Q times a Ritz block is the same combination of Q times the blocks, so only Q Y is a
  // new product); columns are scaled to unit B-norm and directions of ~zero boundary mass (B is zero inside: an
  // unbounded energy ratio, never the minimum; or a block that has become dependent on the others) are dropped.
  std::vector<int> boundary_dof;
  for (int i = 0; i < 2 * n; ++i)
    if (b[i] > 0.0) boundary_dof.push_back(i);
  Eigen::MatrixXd QX = apply_Q(X), P, QP;
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::MatrixXd Y = solver.solve(b.asDiagonal() * X);
    remove_translations(Y);
    const Eigen::MatrixXd QY = apply_Q(Y);
    std::vector<const Eigen::MatrixXd*> blocks{&Y, &X}, q_blocks{&QY, &QX};
    if (P.cols() > 0) blocks.push_back(&P), q_blocks.push_back(&QP);
    const Eigen::Index size = kBlock * static_cast<Eigen::Index>(blocks.size());
    Eigen::MatrixXd Bk = Eigen::MatrixXd::Zero(size, size), Qk(size, size);
    Eigen::MatrixXd rows(static_cast<Eigen::Index>(boundary_dof.size()), size);  // the blocks' boundary rows
    for (size_t a = 0; a < blocks.size(); ++a)
      for (size_t r = 0; r < boundary_dof.size(); ++r)
        rows.block(static_cast<Eigen::Index>(r), kBlock * static_cast<Eigen::Index>(a), 1, kBlock) =
            blocks[a]->row(boundary_dof[r]);
    Eigen::VectorXd weight(static_cast<Eigen::Index>(boundary_dof.size()));
    for (size_t r = 0; r < boundary_dof.size(); ++r) weight[static_cast<Eigen::Index>(r)] = b[boundary_dof[r]];
    Bk = rows.transpose() * weight.asDiagonal() * rows;
    for (size_t a = 0; a < blocks.size(); ++a)
      for (size_t c = 0; c < blocks.size(); ++c)
        Qk.block(kBlock * static_cast<Eigen::Index>(a), kBlock * static_cast<Eigen::Index>(c), kBlock, kBlock) =
            blocks[a]->transpose() * *q_blocks[c];
    Eigen::VectorXd scale = Bk.diagonal().cwiseMax(0.0).cwiseSqrt();
    for (Eigen::Index j = 0; j < size; ++j) scale[j] = scale[j] > 0.0 ? 1.0 / scale[j] : 0.0;
    Bk = scale.asDiagonal() * Bk * scale.asDiagonal();
    Qk = scale.asDiagonal() * Qk * scale.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> mass(0.5 * (Bk + Bk.transpose()));
    if (mass.info() != Eigen::Success) throw std::runtime_error("the conformal map's Rayleigh-Ritz step failed");
    const double largest = mass.eigenvalues().maxCoeff();
    std::vector<Eigen::Index> kept;
    for (Eigen::Index j = 0; j < size; ++j)
      if (mass.eigenvalues()[j] > 1e-8 * largest) kept.push_back(j);
    if (static_cast<int>(kept.size()) < kBlock) throw std::runtime_error("the conformal map's Ritz space collapsed");
    Eigen::MatrixXd T(size, static_cast<Eigen::Index>(kept.size()));  // B-orthonormal basis of the kept directions
    for (size_t j = 0; j < kept.size(); ++j)
      T.col(static_cast<Eigen::Index>(j)) = mass.eigenvectors().col(kept[j]) / std::sqrt(mass.eigenvalues()[kept[j]]);
    const Eigen::MatrixXd reduced = T.transpose() * Qk * T;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(0.5 * (reduced + reduced.transpose()));
    if (ritz.info() != Eigen::Success) throw std::runtime_error("the conformal map's Rayleigh-Ritz step failed");
    // ascending: column 0 is the lowest
    const Eigen::MatrixXd coefficients = scale.asDiagonal() * T * ritz.eigenvectors().leftCols(kBlock);
    // The new X, and the new momentum P: its parts along Y and the old P only (LOBPCG's direction, nearly
    // orthogonal to X, which keeps the next pencil well conditioned).
    Eigen::MatrixXd next_P = Eigen::MatrixXd::Zero(2 * n, kBlock), next_QP = Eigen::MatrixXd::Zero(2 * n, kBlock);
    for (size_t a = 0; a < blocks.size(); ++a) {
      if (a == 1) continue;  // X's part
      const auto c = coefficients.middleRows(kBlock * static_cast<Eigen::Index>(a), kBlock);
      next_P.noalias() += *blocks[a] * c;
      next_QP.noalias() += *q_blocks[a] * c;
    }
    const auto cx = coefficients.middleRows(kBlock, kBlock);
    X = X * cx + next_P;
    QX = QX * cx + next_QP;
    P = std::move(next_P);
    QP = std::move(next_QP);
    const double next = ritz.eigenvalues()[0];
    const double change = std::abs(next - lambda);
    lambda = next;
    if (change <= kTolerance * std::abs(next)) break;
    if (change <= kBijectiveTolerance * std::abs(next) && bijective(X.col(0))) break;
  }
  const Eigen::VectorXd x = X.col(0);
  RowMatrixX2d uv(n, 2);
  for (int v = 0; v < n; ++v) uv.row(v) << x[2 * v], x[2 * v + 1];
  // Scale: the boundary as long as in 3D.
  double length = 0.0;
  for (size_t s = 0; s < loop.size(); ++s) length += (uv.row(loop[(s + 1) % loop.size()]) - uv.row(loop[s])).norm();
  if (length > 0.0) uv *= perimeter / length;
  if (!uv.allFinite()) throw std::runtime_error("the conformal map produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
