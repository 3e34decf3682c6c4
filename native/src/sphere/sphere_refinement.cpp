#include "genusmap/sphere/sphere_refinement.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "genusmap/sphere/star_kernel.h"
#include "sphere/chordal_energy.h"

namespace genusmap {

namespace {

using sphere_internal::corner_triangle;
using sphere_internal::CornerTriangle;
using sphere_internal::positive;
using sphere_internal::triangle_energy;

constexpr double kArmijo = 1e-4;     // sufficient decrease: E(t) <= E(0) - kArmijo * t * |grad|^2
constexpr int kHalvings = 12;        // backtracking steps before a vertex is left where it is
constexpr double kFirstStep = 0.25;  // first trial moves a vertex this fraction of its shortest chordal edge

// The faces around each vertex (CSR), with the corner the vertex is in.
struct VertexFaces {
  std::vector<int> start, face, corner;
};

VertexFaces vertex_faces(const Eigen::Ref<const RowMatrixX3i>& F, Eigen::Index vertices) {
  VertexFaces vf;
  vf.start.assign(static_cast<size_t>(vertices) + 1, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++vf.start[F(f, k) + 1];
  for (size_t v = 0; v + 1 < vf.start.size(); ++v) vf.start[v + 1] += vf.start[v];
  vf.face.resize(vf.start.back());
  vf.corner.resize(vf.start.back());
  std::vector<int> fill(vf.start.begin(), vf.start.end() - 1);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int slot = fill[F(f, k)]++;
      vf.face[slot] = static_cast<int>(f);
      vf.corner[slot] = k;
    }
  return vf;
}

// Moves vertex v to the deepest point of its star's kernel, if the kernel is not empty.
void move_into_kernel(const Eigen::Ref<const RowMatrixX3i>& F, const VertexFaces& faces, int v, RowMatrixX3d& P) {
  std::vector<std::array<Eigen::Vector3d, 2>> link;
  for (int s = faces.start[v]; s < faces.start[v + 1]; ++s) {
    const int f = faces.face[s], k = faces.corner[s];
    link.push_back({P.row(F(f, (k + 1) % 3)).transpose(), P.row(F(f, (k + 2) % 3)).transpose()});
  }
  Eigen::Vector3d point;
  const Eigen::Vector3d here = P.row(v).transpose();
  if (star_kernel_point(link, &here, point)) P.row(v) = point.transpose();
}

class Relaxation {
 public:
  Relaxation(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F, RowMatrixX3d& P,
             SphereEnergy energy)
      : F_(F), P_(P), energy_(energy), faces_(vertex_faces(F, P.rows())) {
    corners_.resize(static_cast<size_t>(3 * F.rows()));
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k)
        corners_[3 * f + k] = corner_triangle(V.row(F(f, k)).transpose(), V.row(F(f, (k + 1) % 3)).transpose(),
                                              V.row(F(f, (k + 2) % 3)).transpose());
    for (Eigen::Index f = 0; f < F.rows(); ++f) surface_area_ += corners_[3 * f].area;
    step_.assign(static_cast<size_t>(P.rows()), 0.0);
  }

  double surface_area() const { return surface_area_; }

  // Chordal triangles are scaled by `scale` (symmetric Dirichlet: to the surface's total area; 1 for conformal).
  void set_scale() {
    scale_ = 1.0;
    if (energy_ != SphereEnergy::symmetric_dirichlet) return;
    double chordal = 0.0;
    for (Eigen::Index f = 0; f < F_.rows(); ++f)
      chordal += 0.5 * (p(F_(f, 1)) - p(F_(f, 0))).cross(p(F_(f, 2)) - p(F_(f, 0))).norm();
    scale_ = chordal > 0.0 ? std::sqrt(surface_area_ / chordal) : 1.0;
  }

  double total_energy() const {
    double e = 0.0;
    for (Eigen::Index f = 0; f < F_.rows(); ++f) e += face_energy(static_cast<int>(f), 0, p(F_(f, 0)), nullptr);
    return e;
  }

  // One pass over the vertices; returns the energy change.
  double sweep() {
    double change = 0.0;
    for (Eigen::Index v = 0; v < P_.rows(); ++v) change += relax(static_cast<int>(v));
    return change;
  }

 private:
  Eigen::Vector3d p(int v) const { return P_.row(v).transpose(); }

  // Energy of face f with its corner k at position q (the other corners where they are).
  double face_energy(int f, int k, const Eigen::Vector3d& q, Eigen::Vector3d* gradient) const {
    const Eigen::Vector3d e1 = scale_ * (p(F_(f, (k + 1) % 3)) - q), e2 = scale_ * (p(F_(f, (k + 2) % 3)) - q);
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double e = triangle_energy(corners_[3 * f + k], e1, e2, energy_, gradient ? &g : nullptr);
    if (gradient) *gradient += scale_ * g;
    return e;
  }

  // The energy of v's triangles with v at q; infinite if one is not positive or, with `slack` (per triangle of v, its
  // storage slack before the move), if the move is not storable (chordal_energy.h).
  double local_energy(int v, const Eigen::Vector3d& q, Eigen::Vector3d* gradient, const double* slack) const {
    double e = 0.0;
    for (int s = faces_.start[v]; s < faces_.start[v + 1]; ++s) {
      const int f = faces_.face[s], k = faces_.corner[s];
      const Eigen::Vector3d b = p(F_(f, (k + 1) % 3)), c = p(F_(f, (k + 2) % 3));
      const bool ok = slack ? sphere_internal::storable_move(slack[s - faces_.start[v]], q, b, c) : positive(q, b, c);
      if (!ok) return std::numeric_limits<double>::infinity();
      e += face_energy(f, k, q, gradient);
    }
    return e;
  }

  double relax(int v) {
    if (faces_.start[v] == faces_.start[v + 1]) return 0.0;
    const Eigen::Vector3d q = p(v);
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    const double e0 = local_energy(v, q, &gradient, nullptr);
    if (!std::isfinite(e0)) return 0.0;
    slack_.clear();
    for (int s = faces_.start[v]; s < faces_.start[v + 1]; ++s) {
      const int f = faces_.face[s], k = faces_.corner[s];
      slack_.push_back(sphere_internal::storage_slack(q, p(F_(f, (k + 1) % 3)), p(F_(f, (k + 2) % 3))));
    }
    const Eigen::Vector3d direction = -(gradient - gradient.dot(q) * q);  // in the tangent plane
    const double slope = direction.squaredNorm();
    if (!(slope > 0.0)) return 0.0;
    // The step never moves the vertex more than kFirstStep of its shortest chordal edge: a longer one could carry it
    // across its own link to where its triangles are positive again but cover the sphere a second time.
    double shortest = std::numeric_limits<double>::infinity();
    for (int s = faces_.start[v]; s < faces_.start[v + 1]; ++s) {
      const int f = faces_.face[s], k = faces_.corner[s];
      shortest = std::min({shortest, (p(F_(f, (k + 1) % 3)) - q).norm(), (p(F_(f, (k + 2) % 3)) - q).norm()});
    }
    const double longest = kFirstStep * shortest / std::sqrt(slope);
    double t = step_[v] > 0.0 ? std::min(2.0 * step_[v], longest) : longest;  // the last step, tried a little longer
    for (int halving = 0; halving <= kHalvings; ++halving, t *= 0.5) {
      const Eigen::Vector3d moved = (q + t * direction).normalized();
      const double e = local_energy(v, moved, nullptr, slack_.data());
      if (e <= e0 - kArmijo * t * slope) {
        P_.row(v) = moved.transpose();
        step_[v] = t;
        return e - e0;
      }
    }
    step_[v] = 0.0;
    return 0.0;
  }

  const Eigen::Ref<const RowMatrixX3i>& F_;
  RowMatrixX3d& P_;
  SphereEnergy energy_;
  VertexFaces faces_;
  std::vector<CornerTriangle> corners_;
  std::vector<double> step_;   // per vertex: its last accepted step length (0: none yet)
  std::vector<double> slack_;  // the storage slack of the relaxed vertex's triangles before its move
  double surface_area_ = 0.0;
  double scale_ = 1.0;
};

}  // namespace

SphereRefineResult refine_sphere_map(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                     RowMatrixX3d& P, const SphereRefineOptions& options) {
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (!positive(P.row(F(f, 0)).transpose(), P.row(F(f, 1)).transpose(), P.row(F(f, 2)).transpose()))
      throw std::invalid_argument("refine_sphere_map needs a map whose triangles are all positive; triangle " +
                                  std::to_string(f) + " is not");
  Relaxation relaxation(V, F, P, options.energy);
  SphereRefineResult result;
  const double area = std::max(relaxation.surface_area(), std::numeric_limits<double>::min());
  relaxation.set_scale();
  double energy = relaxation.total_energy();
  result.initial_energy = result.energy = energy / area;
  for (; result.sweeps < options.sweeps; ++result.sweeps) {
    report_progress(options.progress, static_cast<double>(result.sweeps) / options.sweeps, "refining");
    relaxation.sweep();
    relaxation.set_scale();
    const double next = relaxation.total_energy();
    const double drop = energy - next;
    energy = next;
    if (!(drop > options.tolerance * std::abs(energy))) {
      ++result.sweeps;
      break;
    }
  }
  result.energy = energy / area;
  return result;
}

int untangle_sphere_map(const Eigen::Ref<const RowMatrixX3i>& F, RowMatrixX3d& P, int rounds) {
  const VertexFaces faces = vertex_faces(F, P.rows());
  auto det = [&](int f) { return P.row(F(f, 0)).dot(P.row(F(f, 1)).cross(P.row(F(f, 2)))); };
  auto count_bad = [&]() {
    int bad = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) bad += det(static_cast<int>(f)) > 0.0 ? 0 : 1;
    return bad;
  };
  int bad = count_bad();
  for (int round = 0; round < rounds && bad > 0; ++round) {
    std::vector<char> moving(static_cast<size_t>(P.rows()), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      if (!(det(static_cast<int>(f)) > 0.0))
        for (int k = 0; k < 3; ++k) moving[F(f, k)] = 1;
    for (Eigen::Index v = 0; v < P.rows(); ++v)
      if (moving[v]) move_into_kernel(F, faces, static_cast<int>(v), P);
    // Stop once a round unfolds less than a twentieth of what is still folded: the folds left are then a start's
    // crowding below the precision of the coordinates, which moving vertices into their stars' kernels does not undo.
    const int now = count_bad();
    const bool stalled = round > 0 && (now >= bad || bad - now < bad / 20);
    bad = now;
    if (stalled) break;
  }
  return bad;
}

double sphere_map_energy(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const Eigen::Ref<const RowMatrixX3d>& P, SphereEnergy energy) {
  RowMatrixX3d copy = P;
  Relaxation relaxation(V, F, copy, energy);
  relaxation.set_scale();
  return relaxation.total_energy() / std::max(relaxation.surface_area(), std::numeric_limits<double>::min());
}

}  // namespace genusmap
