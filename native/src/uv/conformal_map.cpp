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
namespace {

constexpr int kBlock = 4;  // vectors per block of the subspace iteration

// B: the boundary's lumped length per loop vertex, for both coordinates (the constraint x^T B x = 1).
struct BoundaryMass {
  Eigen::VectorXd b;  // 2n, zero inside
  double perimeter = 0.0;
};

BoundaryMass boundary_mass(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& loop, int n) {
  BoundaryMass mass;
  mass.b = Eigen::VectorXd::Zero(2 * n);
  for (size_t s = 0; s < loop.size(); ++s) {
    const int i = loop[s], j = loop[(s + 1) % loop.size()];
    const double l = (V.row(i) - V.row(j)).norm();
    mass.perimeter += l;
    for (int c = 0; c < 2; ++c) {
      mass.b[2 * i + c] += 0.5 * l;
      mass.b[2 * j + c] += 0.5 * l;
    }
  }
  if (!(mass.perimeter > 0.0)) throw std::invalid_argument("the boundary loop has zero length");
  return mass;
}

// The conformal energy E = x^T Q x of x = (u_0, v_0, u_1, v_1, ...), Q = 1/2 (L (x) I2) - M with M the symmetric form
// of the boundary area 1/2 sum_{i->j} (u_i v_j - u_j v_i), stored shifted as Q + sigma B.
struct ShiftedEnergy {
  Eigen::SparseMatrix<double> matrix;  // Q + sigma B
  double sigma = 0.0;
};

// Exact cotangent weights: E_C is a sum of per-triangle conformal energies, each >= 0, so Q stays positive
// semi-definite with obtuse (negative) weights. Clamping them, as the harmonic fields do, would change the energy.
// Q is positive semi-definite with the translations as its null space, on which B is definite: Q + sigma B is
// definite and has the same generalized eigenvectors (a shift by B, unlike one by the identity, which weighs every
// interior vertex and bent the result on a 1.3M-face chart). sigma is a 1e-8 of the ratio of their scales. Only
// Q + sigma B is stored (Q x is recovered as (Q + sigma B) x - sigma B x), straight into compressed columns: per
// vertex v, column 2v + c has 1/2 (L (x) I2) in rows 2w + c of its neighbours w and the diagonal, and the boundary
// area form -1/2 sum_{i->j} (u_i v_j - u_j v_i) puts -1/4 at (2 next(v) + 1, 2v) and +1/4 at (2 prev(v) + 1, 2v)
// (c = 0), -1/4 at (2 prev(v), 2v + 1) and +1/4 at (2 next(v), 2v + 1) (c = 1).
ShiftedEnergy shifted_conformal_energy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop,
                                       const Eigen::VectorXd& b) {
  const int n = graph.vertex_count;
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
  double trace_q = 0.0, trace_b = 0.0;
  for (int v = 0; v < n; ++v) trace_q += 2.0 * diagonal[v];
  for (int i = 0; i < 2 * n; ++i) trace_b += b[i];
  ShiftedEnergy q;
  q.sigma = 1e-8 * trace_q / trace_b;
  Eigen::SparseMatrix<double>& shifted = q.matrix;
  shifted.resize(2 * n, 2 * n);
  shifted.resizeNonZeros(2 * (static_cast<Eigen::Index>(graph.vertex_edges.size()) + 3 * n));
  int* outer = shifted.outerIndexPtr();
  int* inner = shifted.innerIndexPtr();
  double* value = shifted.valuePtr();
  std::vector<std::pair<int, double>> column;
  int written = 0;
  for (int v = 0; v < n; ++v)
    for (int c = 0; c < 2; ++c) {
      const int col = 2 * v + c;
      column.clear();
      column.emplace_back(col, diagonal[v] + q.sigma * b[col]);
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
  return q;
}

Eigen::MatrixXd apply_q(const ShiftedEnergy& q, const Eigen::VectorXd& b, const Eigen::MatrixXd& X) {
  Eigen::MatrixXd out = q.matrix * X;
  out.noalias() -= q.sigma * (b.asDiagonal() * X);
  return out;
}

// Removes from each column of X its B-weighted mean translation, per coordinate.
void remove_translations(const Eigen::VectorXd& b, Eigen::MatrixXd& X) {
  const Eigen::Index n = b.size() / 2;
  double mass[2] = {0.0, 0.0};
  for (Eigen::Index v = 0; v < n; ++v) mass[0] += b[2 * v], mass[1] += b[2 * v + 1];
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    for (int c = 0; c < 2; ++c) {
      double moment = 0.0;
      for (Eigen::Index v = 0; v < n; ++v) moment += b[2 * v + c] * X(2 * v + c, j);
      for (Eigen::Index v = 0; v < n; ++v) X(2 * v + c, j) -= moment / mass[c];
    }
}

// The Ritz step needs kBlock directions that are independent on the boundary (B is zero inside). On a nearly flat
// chart BFF is the principal-plane projection up to a similarity, so the start's columns span only two directions;
// each column that is (numerically) a combination of the ones before it, in the B inner product, is replaced by a
// fixed pseudo-random vector. Independent columns are left as they are.
template <class Random>
void replace_dependent_columns(const Eigen::VectorXd& b, Eigen::MatrixXd& X, Random& next_random) {
  constexpr double kDependent = 1e-3;  // relative B-norm left after projecting out the earlier columns
  Eigen::MatrixXd basis(X.rows(), 0);  // B-orthonormal basis of the columns kept so far
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    for (int attempt = 0; attempt < 3; ++attempt) {
      Eigen::VectorXd r = X.col(j);
      const double norm = std::sqrt(r.dot(b.asDiagonal() * r));
      if (basis.cols() > 0) r -= basis * (basis.transpose() * (b.asDiagonal() * r));
      const double left = std::sqrt(std::max(0.0, r.dot(b.asDiagonal() * r)));
      if (norm > 0.0 && left > kDependent * norm) {
        basis.conservativeResize(Eigen::NoChange, basis.cols() + 1);
        basis.col(basis.cols() - 1) = r / left;
        break;
      }
      for (Eigen::Index i = 0; i < X.rows(); ++i) X(i, j) = next_random();
      Eigen::MatrixXd column = X.col(j);
      remove_translations(b, column);
      X.col(j) = column;
    }
  }
}

// The starting block: boundary first flattening (one factorization of the interior Laplacian, half the size of the
// conformal system), a conformal map already within a few percent of the lowest energy, and both its 90-degree turns,
// plus the projection onto the surface's principal plane (both turns). Where BFF fails (e.g. an indefinite interior
// block), two fixed pseudo-random vectors take its place.
Eigen::MatrixXd starting_block(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const SurfaceGraph& graph, const std::vector<int>& loop, const Eigen::VectorXd& b) {
  const int n = graph.vertex_count;
  Eigen::MatrixXd X(2 * n, kBlock);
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
  } catch (const std::runtime_error&) {  // the generic start below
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
  remove_translations(b, X);  // X enters the Ritz space too, where a translation would be a zero-energy map
  replace_dependent_columns(b, X, next_random);
  return X;
}

// The lowest Ritz pairs of (Q, B) over the span of the blocks.
struct RitzPairs {
  Eigen::MatrixXd coefficients;  // the kBlock lowest Ritz vectors as combinations of the blocks' columns
  double lowest = 0.0;           // the lowest Ritz value
};

// The small pencil is built from the blocks directly (B only has boundary entries, and Q times a Ritz block is the
// same combination of Q times the blocks, so q_blocks holds the products already made); columns are scaled to unit
// B-norm and directions of ~zero boundary mass (B is zero inside: an unbounded energy ratio, never the minimum; or a
// block that has become dependent on the others) are dropped.
RitzPairs rayleigh_ritz(const std::vector<const Eigen::MatrixXd*>& blocks,
                        const std::vector<const Eigen::MatrixXd*>& q_blocks, const std::vector<int>& boundary_dof,
                        const Eigen::VectorXd& boundary_weight) {
  const Eigen::Index size = kBlock * static_cast<Eigen::Index>(blocks.size());
  Eigen::MatrixXd Qk(size, size);
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(boundary_dof.size()), size);  // the blocks' boundary rows
  for (size_t a = 0; a < blocks.size(); ++a)
    for (size_t r = 0; r < boundary_dof.size(); ++r)
      rows.block(static_cast<Eigen::Index>(r), kBlock * static_cast<Eigen::Index>(a), 1, kBlock) =
          blocks[a]->row(boundary_dof[r]);
  Eigen::MatrixXd Bk = rows.transpose() * boundary_weight.asDiagonal() * rows;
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
  return {scale.asDiagonal() * T * ritz.eigenvectors().leftCols(kBlock), ritz.eigenvalues()[0]};
}

// The lowest non-trivial generalized eigenvector of (Q, B), by block inverse iteration with Rayleigh-Ritz from the
// block X: each step one kBlock-column solve, the translations removed, then the lowest Ritz vectors in the span of
// the new block Y = (Q + sigma B)^-1 B X, the current block X and the momentum P (LOBPCG: the last step's change of X
// along Y and the older P). The low spectrum is clustered (every holomorphic map has a near-zero conformal energy, and
// they come in pairs, x and x turned by 90 degrees), so Y's span alone converges slowly from a generic start; with X
// and P, and X started near the answer, a few steps suffice. It stops once the lowest Ritz value changes by < 1e-3
// and its map is verified flip-free with a simple boundary, or changes by < 1e-5, or after 100 steps.
Eigen::VectorXd lowest_mode(const Eigen::Ref<const RowMatrixX3i>& F, const std::vector<int>& loop,
                            const ShiftedEnergy& q, const Eigen::VectorXd& b, const SparseSolver& solver,
                            Eigen::MatrixXd X) {
  const Eigen::Index n = b.size() / 2;
  constexpr int kMaxIterations = 100;
  constexpr double kTolerance = 1e-5;           // relative change of the lowest Ritz value: converged
  constexpr double kBijectiveTolerance = 1e-3;  // ... and enough once its map is verified bijective
  double lambda = std::numeric_limits<double>::infinity();
  // The map of x, verified bijective (is_bijective_disk_map). (x and -x, a half turn, are equally good; a mirror
  // image would have a large conformal energy.)
  RowMatrixX2d trial(n, 2);
  auto bijective = [&](const Eigen::VectorXd& x) {
    for (Eigen::Index v = 0; v < n; ++v) trial.row(v) << x[2 * v], x[2 * v + 1];
    return is_bijective_disk_map(F, trial, loop);
  };
  std::vector<int> boundary_dof;
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (b[i] > 0.0) boundary_dof.push_back(static_cast<int>(i));
  Eigen::VectorXd boundary_weight(static_cast<Eigen::Index>(boundary_dof.size()));
  for (size_t r = 0; r < boundary_dof.size(); ++r) boundary_weight[static_cast<Eigen::Index>(r)] = b[boundary_dof[r]];
  Eigen::MatrixXd QX = apply_q(q, b, X), P, QP;
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::MatrixXd Y = solver.solve(b.asDiagonal() * X);
    remove_translations(b, Y);
    const Eigen::MatrixXd QY = apply_q(q, b, Y);
    std::vector<const Eigen::MatrixXd*> blocks{&Y, &X}, q_blocks{&QY, &QX};
    if (P.cols() > 0) blocks.push_back(&P), q_blocks.push_back(&QP);
    const RitzPairs ritz = rayleigh_ritz(blocks, q_blocks, boundary_dof, boundary_weight);
    // The new X, and the new momentum P: its parts along Y and the old P only (LOBPCG's direction, nearly
    // orthogonal to X, which keeps the next pencil well conditioned).
    Eigen::MatrixXd next_P = Eigen::MatrixXd::Zero(2 * n, kBlock), next_QP = Eigen::MatrixXd::Zero(2 * n, kBlock);
    for (size_t a = 0; a < blocks.size(); ++a) {
      if (a == 1) continue;  // X's part
      const auto c = ritz.coefficients.middleRows(kBlock * static_cast<Eigen::Index>(a), kBlock);
      next_P.noalias() += *blocks[a] * c;
      next_QP.noalias() += *q_blocks[a] * c;
    }
    const auto cx = ritz.coefficients.middleRows(kBlock, kBlock);
    X = X * cx + next_P;
    QX = QX * cx + next_QP;
    P = std::move(next_P);
    QP = std::move(next_QP);
    const double change = std::abs(ritz.lowest - lambda);
    lambda = ritz.lowest;
    if (change <= kTolerance * std::abs(lambda)) break;
    if (change <= kBijectiveTolerance * std::abs(lambda) && bijective(X.col(0))) break;
  }
  return X.col(0);
}

}  // namespace

RowMatrixX2d conformal_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                           const SurfaceGraph& graph, const std::vector<int>& loop) {
  const int n = graph.vertex_count;
  if (loop.size() < 3) throw std::invalid_argument("the conformal map needs a boundary loop of at least 3 vertices");
  const BoundaryMass mass = boundary_mass(V, loop, n);
  const ShiftedEnergy q = shifted_conformal_energy(V, F, graph, loop, mass.b);
  SparseSolver solver;
  solver.factor(q.matrix);
  const Eigen::VectorXd x = lowest_mode(F, loop, q, mass.b, solver, starting_block(V, F, graph, loop, mass.b));
  RowMatrixX2d uv(n, 2);
  for (int v = 0; v < n; ++v) uv.row(v) << x[2 * v], x[2 * v + 1];
  // Scale: the boundary as long as in 3D.
  double length = 0.0;
  for (size_t s = 0; s < loop.size(); ++s) length += (uv.row(loop[(s + 1) % loop.size()]) - uv.row(loop[s])).norm();
  if (length > 0.0) uv *= mass.perimeter / length;
  if (!uv.allFinite()) throw std::runtime_error("the conformal map produced non-finite coordinates");
  return uv;
}

}  // namespace genusmap
