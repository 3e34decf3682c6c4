#include "genusmap/solve/sparse_solver.h"

#include <stdexcept>

#ifdef GENUSMAP_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#else
#include <Eigen/SparseCholesky>
#endif

namespace genusmap {

struct SparseSolver::Impl {
#ifdef GENUSMAP_HAVE_CHOLMOD
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> solver;
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
#endif
};

SparseSolver::SparseSolver() : impl_(std::make_unique<Impl>()) {}
SparseSolver::~SparseSolver() = default;

void SparseSolver::factor(const Eigen::SparseMatrix<double>& A) {
  impl_->solver.compute(A);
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
