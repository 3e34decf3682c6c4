#include "genusmap/solve/sparse_solver.h"

#include <stdexcept>

#ifdef GENUSMAP_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#else
#include <Eigen/SparseCholesky>
#endif

namespace genusmap {

namespace {
// Measured on this project's 2-core machines (mesh Laplacians and SLIM's 2x2-block systems): CHOLMOD's simplicial
// factorization is 2-5x faster than the supernodal one below ~1.5M non-zeros (the supernodes are small and BLAS calls
// cost more than they save); above, the supernodal one wins.
constexpr Eigen::Index kSupernodalFrom = 1500000;
}  // namespace

struct SparseSolver::Impl {
#ifdef GENUSMAP_HAVE_CHOLMOD
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>> solver;
  void choose(const Eigen::SparseMatrix<double>& A) {
    solver.setMode(A.nonZeros() < kSupernodalFrom ? Eigen::CholmodSimplicialLLt : Eigen::CholmodSupernodalLLt);
  }
#else
  void choose(const Eigen::SparseMatrix<double>&) {}
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
#endif
};

SparseSolver::SparseSolver() : impl_(std::make_unique<Impl>()) {}
SparseSolver::~SparseSolver() = default;

void SparseSolver::factor(const Eigen::SparseMatrix<double>& A) {
  impl_->choose(A);
  impl_->solver.compute(A);
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse factorization failed (" + backend() + "): the matrix is not positive definite");
}

void SparseSolver::analyze_pattern(const Eigen::SparseMatrix<double>& A) {
  impl_->choose(A);
  impl_->solver.analyzePattern(A);
  if (impl_->solver.info() != Eigen::Success) throw std::runtime_error("sparse symbolic analysis failed (" + backend() + ")");
}

void SparseSolver::refactor(const Eigen::SparseMatrix<double>& A) {
  impl_->solver.factorize(A);
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse factorization failed (" + backend() + "): the matrix is not positive definite");
}

Eigen::MatrixXd SparseSolver::solve(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd x = impl_->solver.solve(b);
  if (impl_->solver.info() != Eigen::Success) throw std::runtime_error("sparse solve failed (" + backend() + ")");
  return x;
}

std::string SparseSolver::backend() {
#ifdef GENUSMAP_HAVE_CHOLMOD
  return "cholmod";
#else
  return "eigen-ldlt";
#endif
}

}  // namespace genusmap
