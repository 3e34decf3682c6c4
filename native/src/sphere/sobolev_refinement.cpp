#include "genusmap/sphere/sobolev_refinement.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "genusmap/common/parallel_for.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/triangle_kernels.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/sphere/sphere_metrics.h"
#include "sphere/chordal_energy.h"

namespace genusmap {

namespace {

using sphere_internal::CornerTriangle;
using sphere_internal::triangle_energy;

constexpr double kArmijo = 1e-4;       // sufficient decrease: E(t) <= E(0) - kArmijo * t * <g, d>
constexpr int kHalvings = 20;          // backtracking steps before the descent gives up
constexpr double kLongestMove = 0.25;  // no vertex moves farther than this (on the unit sphere) in one step
constexpr double kMassWeight = 1.0;    // (L + kMassWeight M / area): below the sphere's first eigenvalue (8 pi / area)
// Steps in a row that must each lower the energy by less than the tolerance before the descent stops: one step cut
// short because a longer one would have flipped a triangle can gain little far from the minimum.
constexpr int kPatience = 3;
// Nor is a slow tail worth its steps: the descent also stops once the last kWindow steps together lowered the energy
// by less than kWindowDrop of it (each step costs a solve, and such a tail barely changes the map).
constexpr int kWindow = 10;
constexpr double kWindowDrop = 1e-3;
// Loops over triangles and vertices run in kBlocks fixed blocks (parallel_blocks), their sums added in block order:
// the map does not depend on the number of cores. A loop of fewer than 2 kLeast items runs on one thread.
constexpr size_t kBlocks = 8;
constexpr size_t kLeast = 16384;

size_t items(Eigen::Index n) { return static_cast<size_t>(n); }

Eigen::Vector3d row(const RowMatrixX3d& P, int v) { return P.row(v).transpose(); }

// The energy of every chordal triangle against its surface triangle, with the chordal triangles scaled by `scale`.
class ChordalEnergy {
 public:
  ChordalEnergy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, SphereEnergy energy)
      : F_(F), energy_(energy) {
    corners_.resize(static_cast<size_t>(F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      corners_[f] = sphere_internal::corner_triangle(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(),
                                                     V.row(F(f, 2)).transpose());
      surface_area_ += corners_[f].area;
    }
  }

  double surface_area() const { return surface_area_; }

  // Symmetric Dirichlet compares the chordal triangles scaled to the surface's total area (conformal: scale 1).
  void set_scale(const RowMatrixX3d& P) {
    scale_ = 1.0;
    if (energy_ != SphereEnergy::symmetric_dirichlet) return;
    double chordal = 0.0;
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      chordal += triangle_area(row(P, F_(f, 0)), row(P, F_(f, 1)), row(P, F_(f, 2)));
    scale_ = chordal > 0.0 ? std::sqrt(surface_area_ / chordal) : 1.0;
  }

  double value(const RowMatrixX3d& P) const {
    std::array<double, kBlocks> e{};
    parallel_blocks(
        items(F_.rows()), kBlocks,
        [&](size_t b, size_t begin, size_t end) {
          double sum = 0.0;  // (a local sum: blocks' sums side by side in memory would share a cache line)
          for (size_t f = begin; f < end && std::isfinite(sum); ++f) sum += triangle_value(P, f);
          e[b] = sum;
        },
        kLeast);
    return std::accumulate(e.begin(), e.end(), 0.0);
  }

  // The energy of triangle f.
  double triangle_value(const RowMatrixX3d& P, size_t f) const {
    const Eigen::Vector3d q = row(P, F_(f, 0));
    return triangle_energy(corners_[f], scale_ * (row(P, F_(f, 1)) - q), scale_ * (row(P, F_(f, 2)) - q), energy_,
                           nullptr);
  }

  // The energy, and its gradient with respect to every position in G (one evaluation per triangle gives all three
  // corners' gradients). The triangles' two halves add into G and `half` (two blocks: two threads where the machine
  // has the cores), then `half` into G.
  double gradient(const RowMatrixX3d& P, RowMatrixX3d& G, RowMatrixX3d& half) const {
    std::array<double, 2> e{};
    std::array<RowMatrixX3d*, 2> into{&G, &half};
    parallel_blocks(
        items(F_.rows()), 2,
        [&](size_t b, size_t begin, size_t end) {
          RowMatrixX3d& sum = *into[b];
          sum.setZero(P.rows(), 3);
          double energy = 0.0;
          for (size_t f = begin; f < end; ++f) {
            const Eigen::Vector3d q = row(P, F_(f, 0));
            Eigen::Vector3d g0 = Eigen::Vector3d::Zero(), g1 = Eigen::Vector3d::Zero(), g2 = Eigen::Vector3d::Zero();
            energy += triangle_energy(corners_[f], scale_ * (row(P, F_(f, 1)) - q), scale_ * (row(P, F_(f, 2)) - q),
                                      energy_, g0, g1, g2);
            sum.row(F_(f, 0)) += scale_ * g0.transpose();
            sum.row(F_(f, 1)) += scale_ * g1.transpose();
            sum.row(F_(f, 2)) += scale_ * g2.transpose();
          }
          e[b] = energy;
        },
        kLeast);
    parallel_blocks(
        items(G.rows()), kBlocks,
        [&](size_t, size_t begin, size_t end) {
          for (size_t v = begin; v < end; ++v) G.row(v) += half.row(v);
        },
        kLeast);
    return e[0] + e[1];
  }

 private:
  const Eigen::Ref<const RowMatrixX3i>& F_;
  SphereEnergy energy_;
  std::vector<CornerTriangle> corners_;  // per triangle, from its corner 0
  double surface_area_ = 0.0;
  double scale_ = 1.0;
};

// Each row of D without its component along the position of the same row of P (the unit normal there).
void project_to_tangent_planes(const RowMatrixX3d& P, RowMatrixX3d& D) {
  parallel_blocks(
      items(P.rows()), kBlocks,
      [&](size_t, size_t begin, size_t end) {
        for (size_t v = begin; v < end; ++v) D.row(v) -= D.row(v).dot(P.row(v)) * P.row(v);
      },
      kLeast);
}

// Per triangle, its storage slack (chordal_energy.h), into `slack`.
void storage_slacks(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX3d& P, std::vector<double>& slack) {
  slack.resize(items(F.rows()));
  parallel_blocks(
      slack.size(), kBlocks,
      [&](size_t, size_t begin, size_t end) {
        for (size_t f = begin; f < end; ++f)
          slack[f] = sphere_internal::storage_slack(row(P, F(f, 0)), row(P, F(f, 1)), row(P, F(f, 2)));
      },
      kLeast);
}

// trial = P - t D, each row normalised onto the unit sphere.
void step_along(const RowMatrixX3d& P, const RowMatrixX3d& D, double t, RowMatrixX3d& trial) {
  trial.resize(P.rows(), 3);
  parallel_blocks(
      items(P.rows()), kBlocks,
      [&](size_t, size_t begin, size_t end) {
        for (size_t v = begin; v < end; ++v) trial.row(v) = (P.row(v) - t * D.row(v)).normalized();
      },
      kLeast);
}

// The arrays a step needs, kept from one step to the next: on a million-triangle map each is tens of megabytes, and
// fresh ones every step cost more page faults than the solve.
struct StepBuffers {
  RowMatrixX3d G, D, trial, half;  // half: the gradient of the second half of the triangles
  Eigen::MatrixXd rhs, solution;   // the solver's column-major copies of G and D
  std::vector<double> slack;
};

// Every triangle's move from its slack before storable, and the spherical areas summing to 4 pi: a bijection onto the
// sphere that stays one once stored.
bool bijective(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX3d& P, const std::vector<double>& slack) {
  std::array<double, kBlocks> area{};
  std::array<char, kBlocks> storable{};
  parallel_blocks(
      items(F.rows()), kBlocks,
      [&](size_t block, size_t begin, size_t end) {
        double sum = 0.0;
        for (size_t f = begin; f < end; ++f) {
          const Eigen::Vector3d a = row(P, F(f, 0)), b = row(P, F(f, 1)), c = row(P, F(f, 2));
          if (!sphere_internal::storable_move(slack[f], a, b, c)) return;
          sum += signed_spherical_area(a, b, c);
        }
        area[block] = sum;
        storable[block] = 1;
      },
      kLeast);
  if (std::find(storable.begin(), storable.end(), 0) != storable.end()) return false;
  return std::abs(std::accumulate(area.begin(), area.end(), 0.0) / (4.0 * M_PI) - 1.0) < 1e-6;
}

// (L + kMassWeight M / area), L the surface's cotangent Laplacian and M its lumped (vertex) areas.
Eigen::SparseMatrix<double> sobolev_metric(const Eigen::Ref<const RowMatrixX3d>& V,
                                           const Eigen::Ref<const RowMatrixX3i>& F, double area) {
  Eigen::SparseMatrix<double> A = cotan_laplacian(V, F);
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double t = triangle_area(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose());
    for (int k = 0; k < 3; ++k) mass[F(f, k)] += t / 3.0;
  }
  const double floor = 1e-12 * mass.mean();
  for (Eigen::Index v = 0; v < V.rows(); ++v) A.coeffRef(v, v) += kMassWeight * std::max(mass[v], floor) / area;
  return A;
}

// A step from P along -D (slope = <G, D> > 0): the longest one that moves no vertex farther than kLongestMove and no
// farther than twice the last accepted step, halved until the map stays a bijection and the energy drops enough.
// Returns the energy after it (P moved, `step` its length), or NaN if no step was accepted (P unchanged).
double line_search(const ChordalEnergy& energy, const Eigen::Ref<const RowMatrixX3i>& F, RowMatrixX3d& P,
                   StepBuffers& b, double e, double slope, double& step) {
  storage_slacks(F, P, b.slack);
  double t = kLongestMove / b.D.rowwise().norm().maxCoeff();
  if (step > 0.0) t = std::min(t, 2.0 * step);
  for (int halving = 0; halving <= kHalvings; ++halving, t *= 0.5) {
    step_along(P, b.D, t, b.trial);
    if (!bijective(F, b.trial, b.slack)) continue;
    const double next = energy.value(b.trial);
    if (next <= e - kArmijo * t * slope) {
      step = t;
      P.swap(b.trial);
      return next;
    }
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

SphereRefineResult sobolev_refine_sphere_map(const Eigen::Ref<const RowMatrixX3d>& V,
                                             const Eigen::Ref<const RowMatrixX3i>& F, RowMatrixX3d& P,
                                             const SphereRefineOptions& options, const MapMeasure& measure,
                                             const std::vector<int>& vertex_rank) {
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!sphere_internal::positive(row(P, F(f, 0)), row(P, F(f, 1)), row(P, F(f, 2))))
      throw std::invalid_argument("sobolev_refine_sphere_map needs a map whose triangles are all positive; triangle " +
                                  std::to_string(f) + " is not");
  ChordalEnergy energy(V, F, options.energy);
  const double area = std::max(energy.surface_area(), std::numeric_limits<double>::min());
  SparseSolver solver;
  std::vector<int> every(static_cast<size_t>(V.rows()));
  std::iota(every.begin(), every.end(), 0);
  solver.factor(sobolev_metric(V, F, area), ranked_order(vertex_rank, every));
  SphereRefineResult result;
  energy.set_scale(P);
  double e = energy.value(P);
  result.initial_energy = e / area;
  StepBuffers b;
  RowMatrixX3d best = measure ? P : RowMatrixX3d();
  double best_measure = measure ? measure(P) : 0.0;
  int best_steps = 0;
  double step = 0.0;             // the last accepted step length (0: none yet)
  int small_drops = 0;           // steps in a row that lowered the energy by less than the tolerance
  int no_better = 0;             // steps in a row that did not lower the measure
  std::vector<double> energies;  // of the start and after each step, each at its own scale (set_scale)
  auto slow_tail = [&]() {
    const size_t n = energies.size();
    return n > kWindow && energies[n - 1 - kWindow] - energies[n - 1] < kWindowDrop * std::abs(energies[n - 1]);
  };
  while (result.sweeps < options.sweeps && small_drops < kPatience && no_better < kPatience) {
    report_progress(options.progress, static_cast<double>(result.sweeps) / options.sweeps, "refining");
    e = energy.gradient(P, b.G, b.half);
    energies.push_back(e);
    if (slow_tail()) break;
    project_to_tangent_planes(P, b.G);
    b.rhs = b.G;
    solver.solve(b.rhs, b.solution);
    b.D = b.solution;
    project_to_tangent_planes(P, b.D);
    const double slope = (b.G.array() * b.D.array()).sum();
    if (!(slope > 0.0)) break;
    const double next = line_search(energy, F, P, b, e, slope, step);
    if (!std::isfinite(next)) break;
    ++result.sweeps;
    small_drops = e - next <= options.tolerance * std::abs(next) ? small_drops + 1 : 0;
    if (measure) {
      const double m = measure(P);
      no_better = m < best_measure ? 0 : no_better + 1;
      if (m < best_measure) {
        best = P;
        best_measure = m;
        best_steps = result.sweeps;
      }
    }
    energy.set_scale(P);
  }
  if (measure) {
    P.swap(best);
    result.sweeps = best_steps;
    energy.set_scale(P);
  }
  result.energy = energy.value(P) / area;
  return result;
}

}  // namespace genusmap
