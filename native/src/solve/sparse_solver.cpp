#include "genusmap/solve/sparse_solver.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

#ifdef GENUSMAP_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#else
#include <Eigen/SparseCholesky>
#endif

namespace genusmap {

namespace {
#ifdef GENUSMAP_HAVE_CHOLMOD
// CHOLMOD's supernodal factorization (dense blocks through BLAS) beats its simplicial one where the factor needs
// many operations per non-zero (the large dense fronts of big meshes); where it needs few, the BLAS calls cost more
// than they save, and its solves are slower at every size. CHOLMOD chooses after ordering, by this ratio: on this
// project's 2-core machines the factorizations of mesh Laplacians break even near 200, and the switch sits above
// that for the solves.
constexpr double kSupernodalSwitch = 250.0;

// Eigen's CHOLMOD wrapper, plus a symbolic analysis with a given fill-reducing order (CHOLMOD_GIVEN) and access to
// the order a factorization used. Only the lower triangle of a matrix is read (stype -1).
class Cholmod : public Eigen::CholmodBase<Eigen::SparseMatrix<double>, Eigen::Lower, Cholmod> {
  using Base = Eigen::CholmodBase<Eigen::SparseMatrix<double>, Eigen::Lower, Cholmod>;

 public:
  // Library code never prints: CHOLMOD's own messages (print level 3 by default, warnings such as "not positive
  // definite" included) are switched off; its failures reach the caller as exceptions through info().
  Cholmod() {
    m_cholmod.print = 0;
    m_cholmod.error_handler = nullptr;
  }
  // Supernodal or simplicial, as CHOLMOD finds after ordering (kSupernodalSwitch); a simplicial factor ends as LL'
  // (a supernodal one is).
  void choose() {
    m_cholmod.supernodal = CHOLMOD_AUTO;
    m_cholmod.supernodal_switch = kSupernodalSwitch;
    m_cholmod.final_asis = 0;
    m_cholmod.final_super = 1;
    m_cholmod.final_ll = 1;
  }
  // CHOLMOD's own choice of order (AMD, or METIS where it fills less), as Eigen's analyzePattern.
  void analyze(const Eigen::SparseMatrix<double>& A) { Base::analyzePattern(A); }
  void analyze(const Eigen::SparseMatrix<double>& A, std::vector<int> order) {
    free_factor();
    cholmod_sparse a =
        Eigen::viewAsCholmod(Eigen::Ref<Eigen::SparseMatrix<double>>(const_cast<Eigen::SparseMatrix<double>&>(A)));
    a.stype = -1;
    const int methods = m_cholmod.nmethods, ordering = m_cholmod.method[0].ordering;
    m_cholmod.nmethods = 1;
    m_cholmod.method[0].ordering = CHOLMOD_GIVEN;
    m_cholmodFactor = cholmod_analyze_p(&a, order.data(), nullptr, 0, &m_cholmod);
    m_cholmod.nmethods = methods;
    m_cholmod.method[0].ordering = ordering;
    this->m_isInitialized = true;
    this->m_info = m_cholmodFactor ? Eigen::Success : Eigen::NumericalIssue;
    m_analysisIsOk = m_cholmodFactor != nullptr;
    m_factorizationIsOk = false;
  }
  ~Cholmod() { free_workspace(); }
  // A x = b into x, CHOLMOD's solution and workspace kept from one call to the next (cholmod_solve2): a descent
  // that solves once a step then allocates nothing there, where fresh tens-of-megabyte buffers a step cost page
  // faults that outweigh the solve. Returns false if CHOLMOD fails.
  bool solve_reusing(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
    if (!m_factorizationIsOk || m_info != Eigen::Success) return false;         // no factor, or a failed one
    cholmod_dense rhs = Eigen::viewAsCholmod(const_cast<Eigen::MatrixXd&>(b));  // read only
    if (!cholmod_solve2(CHOLMOD_A, m_cholmodFactor, &rhs, nullptr, &solution_, nullptr, &work_y_, &work_e_, &m_cholmod))
      return false;
    x.resize(b.rows(), b.cols());
    x = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(solution_->x), b.rows(), b.cols());
    return true;
  }
  std::vector<int> order() const {
    if (!m_cholmodFactor || !m_cholmodFactor->Perm) return {};
    const int* p = static_cast<const int*>(m_cholmodFactor->Perm);
    return std::vector<int>(p, p + m_cholmodFactor->n);
  }

 private:
  void free_factor() {
    if (m_cholmodFactor) cholmod_free_factor(&m_cholmodFactor, &m_cholmod);
    m_cholmodFactor = nullptr;
  }
  void free_workspace() {
    for (cholmod_dense** d : {&solution_, &work_y_, &work_e_})
      if (*d) cholmod_free_dense(d, &m_cholmod);
  }
  mutable cholmod_dense* solution_ = nullptr;
  mutable cholmod_dense* work_y_ = nullptr;
  mutable cholmod_dense* work_e_ = nullptr;
};
#endif
// CHOLMOD crashes on a matrix without rows: every entry point refuses one (and a non-square one) instead.
void check_square(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() == 0 || A.rows() != A.cols())
    throw std::invalid_argument("sparse factorization needs a square matrix with rows (got " +
                                std::to_string(A.rows()) + " x " + std::to_string(A.cols()) + ")");
}

}  // namespace

struct SparseSolver::Impl {
#ifdef GENUSMAP_HAVE_CHOLMOD
  Cholmod solver;
  void choose() { solver.choose(); }
#else
  void choose() {}
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
#endif
};

SparseSolver::SparseSolver() : impl_(std::make_unique<Impl>()) {}
SparseSolver::~SparseSolver() = default;

void SparseSolver::factor(const Eigen::SparseMatrix<double>& A) {
  check_square(A);
  impl_->choose();
  impl_->solver.compute(A);
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse factorization failed (" + backend() + "): the matrix is not positive definite");
}

void SparseSolver::factor(const Eigen::SparseMatrix<double>& A, const std::vector<int>& order) {
  check_square(A);
  if (order.empty()) {
    factor(A);
    return;
  }
  if (order.size() != static_cast<size_t>(A.rows())) throw std::invalid_argument("the order needs one entry per row");
  std::vector<char> seen(order.size(), 0);
  for (int r : order) {
    if (r < 0 || r >= static_cast<int>(order.size()) || seen[r])
      throw std::invalid_argument("the order is not a permutation");
    seen[r] = 1;
  }
#ifdef GENUSMAP_HAVE_CHOLMOD
  impl_->choose();
  impl_->solver.analyze(A, order);
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse symbolic analysis failed (" + backend() + ") for the given order");
  impl_->solver.factorize(A);
#else
  impl_->solver.compute(A);                                // Eigen's LDL^T orders the matrix itself
#endif
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse factorization failed (" + backend() + "): the matrix is not positive definite");
}

std::vector<int> SparseSolver::ordering() const {
#ifdef GENUSMAP_HAVE_CHOLMOD
  return impl_->solver.order();
#else
  const auto& p = impl_->solver.permutationP().indices();  // row i of A goes to p[i]
  std::vector<int> order(static_cast<size_t>(p.size()));
  for (Eigen::Index i = 0; i < p.size(); ++i) order[p[i]] = static_cast<int>(i);
  return order;
#endif
}

void SparseSolver::analyze_pattern(const Eigen::SparseMatrix<double>& A) {
  check_square(A);
  impl_->choose();
#ifdef GENUSMAP_HAVE_CHOLMOD
  impl_->solver.analyze(A);
#else
  impl_->solver.analyzePattern(A);
#endif
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse symbolic analysis failed (" + backend() + ")");
}

void SparseSolver::refactor(const Eigen::SparseMatrix<double>& A) {
  check_square(A);
  impl_->solver.factorize(A);
  if (impl_->solver.info() != Eigen::Success)
    throw std::runtime_error("sparse factorization failed (" + backend() + "): the matrix is not positive definite");
}

Eigen::MatrixXd SparseSolver::solve(const Eigen::MatrixXd& b) const {
  Eigen::MatrixXd x = impl_->solver.solve(b);
  if (impl_->solver.info() != Eigen::Success) throw std::runtime_error("sparse solve failed (" + backend() + ")");
  return x;
}

void SparseSolver::solve(const Eigen::MatrixXd& b, Eigen::MatrixXd& x) const {
#ifdef GENUSMAP_HAVE_CHOLMOD
  const bool ok = impl_->solver.solve_reusing(b, x);
#else
  x = impl_->solver.solve(b);
  const bool ok = impl_->solver.info() == Eigen::Success;
#endif
  if (!ok) throw std::runtime_error("sparse solve failed (" + backend() + ")");
}

std::string SparseSolver::backend() {
#ifdef GENUSMAP_HAVE_CHOLMOD
  return "cholmod";
#else
  return "eigen-ldlt";
#endif
}

std::vector<int> elimination_rank(const Eigen::SparseMatrix<double>& A) {
  SparseSolver solver;
  solver.analyze_pattern(A);
  const std::vector<int> order = solver.ordering();
  std::vector<int> rank(order.size(), -1);
  for (size_t step = 0; step < order.size(); ++step) rank[order[step]] = static_cast<int>(step);
  return rank;
}

std::vector<int> ranked_order(const std::vector<int>& rank, const std::vector<int>& unknown_vertex) {
  std::vector<std::pair<int, int>> ranked;  // (rank, unknown)
  ranked.reserve(unknown_vertex.size());
  for (size_t i = 0; i < unknown_vertex.size(); ++i) {
    const int v = unknown_vertex[i];
    if (v < 0 || static_cast<size_t>(v) >= rank.size() || rank[v] < 0) return {};
    ranked.push_back({rank[v], static_cast<int>(i)});
  }
  std::sort(ranked.begin(), ranked.end());
  for (size_t j = 1; j < ranked.size(); ++j)
    if (ranked[j].first == ranked[j - 1].first) return {};
  std::vector<int> order;
  order.reserve(ranked.size());
  for (const auto& r : ranked) order.push_back(r.second);
  return order;
}

}  // namespace genusmap
