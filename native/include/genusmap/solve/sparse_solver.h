#pragma once
/// @file sparse_solver.h
/// One wrapper over sparse symmetric positive definite solvers: CHOLMOD (SuiteSparse) when genusmap was built with
/// it, Eigen's SimplicialLDLT otherwise. Factor once, solve many.

#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

namespace genusmap {

class SparseSolver {
 public:
  SparseSolver();
  ~SparseSolver();
  SparseSolver(const SparseSolver&) = delete;
  SparseSolver& operator=(const SparseSolver&) = delete;

  /// Factors A (symmetric positive definite). Only A's lower triangle (diagonal included) is read, so a matrix
  /// may store just that. Throws std::runtime_error if the factorization fails, std::invalid_argument for a matrix
  /// without rows or not square (every entry point below refuses those too).
  void factor(const Eigen::SparseMatrix<double>& A);
  /// Factors A eliminating its rows in the given order (a permutation of 0..n-1: order[i] is the row eliminated i-th),
  /// e.g. the ordering() of a matrix A is part of, restricted to A's rows: no fill-reducing ordering is computed.
  /// An empty order: as factor(A). The Eigen backend orders A itself. Throws std::invalid_argument if order is
  /// neither empty nor a permutation of A's rows.
  void factor(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order);
  /// The elimination order of the last factorization (see factor above); empty if the backend does not say.
  std::vector<int> ordering() const;
  /// Symbolic analysis of A's pattern once, then `refactor` for each new matrix with the same pattern (the
  /// fill-reducing ordering and the supernode structure are reused). Throws std::runtime_error on failure.
  void analyze_pattern(const Eigen::SparseMatrix<double>& A);
  void refactor(const Eigen::SparseMatrix<double>& A);
  /// Solves A x = b for the factored A.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;
  /// The same into x, reusing x's storage and the solver's own workspace from the last call: for loops that solve
  /// once a step with right-hand sides of one size (large fresh buffers each step cost page faults). Not for
  /// concurrent use of one solver.
  void solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const;
  /// "cholmod" or "eigen-ldlt"
  static std::string backend();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Per row of A, the step at which a fill-reducing elimination of A's pattern eliminates it (CHOLMOD's ordering of a
/// symbolic analysis alone, no numeric factorization); empty with a backend that does not say. Systems on subsets of
/// the same mesh's vertices can then share it (ranked_order) instead of each computing an ordering of its own.
std::vector<int> elimination_rank(const Eigen::SparseMatrix<double>& A);

/// The unknowns (unknown_vertex[i]: the vertex of unknown i) in the order of their vertices' ranks, for
/// SparseSolver::factor(A, order); empty (order yourself) unless `rank` ranks every one of them distinctly.
std::vector<int> ranked_order(const std::vector<int>& rank, const std::vector<int>& unknown_vertex);

/// Per vertex of a part of a mesh (vertex[i]: the mesh's vertex it is, e.g. a sub-mesh's or a cut mesh's vertex
/// list), the mesh's `rank` of it: the rank the part's own systems share; empty if `rank` is (no rank to share).
template <class VertexList>
std::vector<int> part_rank(const std::vector<int>& rank, const VertexList& vertex) {
  std::vector<int> part;
  if (rank.empty()) return part;
  part.reserve(static_cast<size_t>(vertex.size()));
  for (decltype(vertex.size()) i = 0; i < vertex.size(); ++i) {
    const auto v = vertex[i];
    part.push_back(v >= 0 && static_cast<size_t>(v) < rank.size() ? rank[static_cast<size_t>(v)] : -1);
  }
  return part;
}

/// A factorization lent to a smaller system: `solver` has factored a matrix whose principal submatrix on the rows
/// `row[i]` (one per unknown i of the smaller system, distinct) is the smaller system's matrix, every other row and
/// column being the identity's. Solving it with right-hand sides placed at those rows (zero elsewhere) solves the
/// smaller system, with no factorization of its own. Valid while the lender keeps that factorization.
struct LentFactor {
  const SparseSolver* solver = nullptr;
  Eigen::Index rows = 0;  ///< of the factored matrix
  std::vector<int> row;   ///< per vertex of the borrower (the lender says which vertices): its row, or -1
};

}  // namespace genusmap
