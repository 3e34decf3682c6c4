#include "genusmap/sphere/poisson_cap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "genusmap/cut/fill_holes.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/polygon_triangulation.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

namespace {

// The rim's angles by arc length from its first vertex, increasing within [0, 2 pi).
std::vector<double> arc_length_angles(const Eigen::Ref<const RowMatrixX3d>& rim) {
  const Eigen::Index m = rim.rows();
  std::vector<double> cumulative(static_cast<size_t>(m) + 1, 0.0);
  for (Eigen::Index k = 0; k < m; ++k) cumulative[k + 1] = cumulative[k] + (rim.row((k + 1) % m) - rim.row(k)).norm();
  const double total = cumulative[m];
  std::vector<double> angles(static_cast<size_t>(m));
  for (Eigen::Index k = 0; k < m; ++k) {
    // equal spacing where the rim has no length; never two equal angles
    angles[k] = total > 0.0 ? 2.0 * M_PI * cumulative[k] / total : 2.0 * M_PI * k / m;
    if (k > 0) angles[k] = std::max(angles[k], angles[k - 1] + 1e-9);
  }
  if (angles.back() >= 2.0 * M_PI)
    for (Eigen::Index k = 0; k < m; ++k) angles[k] = 2.0 * M_PI * k / m;
  return angles;
}

// The rim's plane: its centre, the unit normal of its vector area (the way the cap's faces face) and two axes in it.
struct RimPlane {
  Eigen::RowVector3d centre, n, e1, e2;
};

RimPlane rim_plane(const Eigen::Ref<const RowMatrixX3d>& rim) {
  const Eigen::Index m = rim.rows();
  RimPlane p;
  p.centre = rim.colwise().mean();
  Eigen::RowVector3d area = Eigen::RowVector3d::Zero();
  for (Eigen::Index k = 0; k < m; ++k) area += (rim.row(k) - p.centre).cross(rim.row((k + 1) % m) - p.centre);
  if (!(area.norm() > 0.0)) area = Eigen::RowVector3d::UnitZ();
  p.n = area.normalized();
  p.e1 = (rim.row(0) - p.centre) - (rim.row(0) - p.centre).dot(p.n) * p.n;
  if (!(p.e1.norm() > 0.0)) p.e1 = p.n.unitOrthogonal();
  p.e1.normalize();
  p.e2 = p.n.cross(p.e1);
  return p;
}

// The similarity a u + t (complex, in the plane's axes) taking the template's rim to the rim projected on the plane.
std::pair<std::complex<double>, std::complex<double>> fit_similarity(const Eigen::Ref<const RowMatrixX3d>& rim,
                                                                     const RimPlane& plane, const DiskCap& disk) {
  using C = std::complex<double>;
  const Eigen::Index m = rim.rows();
  std::vector<C> z(static_cast<size_t>(m)), w(static_cast<size_t>(m));
  C zc = 0.0, wc = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::RowVector3d d = rim.row(k) - plane.centre;
    z[k] = C(d.dot(plane.e1), d.dot(plane.e2));
    w[k] = C(disk.disk(k, 0), disk.disk(k, 1));
    zc += z[k], wc += w[k];
  }
  zc /= static_cast<double>(m), wc /= static_cast<double>(m);
  C num = 0.0;
  double den = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) num += (z[k] - zc) * std::conj(w[k] - wc), den += std::norm(w[k] - wc);
  C a = den > 0.0 ? num / den : C(1.0, 0.0);
  if (!(std::abs(a) > 0.0)) a = C(1.0, 0.0);
  return {a, zc - a * wc};
}

// The dome's height over the radius, h (the dome is h * radius * (1 - |u|^2) along n): its rim slope 2 h is the mean
// slope of the departures (each the tangent of its angle over the plane, kept below that of 75 degrees), scaled by
// dome_scale, the apex at most max_apex.
double dome_height(const Eigen::Ref<const RowMatrixX3d>& departure, const Eigen::RowVector3d& n, double radius,
                   double max_apex, double dome_scale) {
  double slope = 0.0;
  int counted = 0;
  for (Eigen::Index k = 0; k < departure.rows(); ++k) {
    const Eigen::RowVector3d d = departure.row(k);
    if (!(d.norm() > 0.0)) continue;
    const double s = std::clamp(d.normalized().dot(n), -1.0, 1.0);
    slope += std::tan(std::clamp(std::asin(s), -1.3, 1.3));
    ++counted;
  }
  double h = counted > 0 ? std::clamp(0.5 * slope / counted, -1.0, 1.0) * std::clamp(dome_scale, 0.0, 1.0) : 0.0;
  if (radius > 0.0 && std::abs(h) * radius > std::max(max_apex, 0.0))
    h = std::copysign(std::max(max_apex, 0.0) / radius, h);
  return h;
}

// The template's interior Laplacian (cotangent weights of its flat positions) with the rim fixed, factored once for
// the dome's solve and the stitch's.
class TemplateSolve {
 public:
  explicit TemplateSolve(const DiskCap& disk) : m_(disk.boundary) {
    RowMatrixX3d flat = RowMatrixX3d::Zero(disk.disk.rows(), 3);
    flat.leftCols(2) = disk.disk;
    const SurfaceGraph graph = build_surface_graph(flat, disk.faces);
    std::vector<int> fixed(static_cast<size_t>(m_));
    for (int k = 0; k < m_; ++k) fixed[k] = k;
    L_ = dirichlet_laplacian(graph, cotan_edge_weights(flat, disk.faces, graph), fixed);
    if (L_.free_count() > 0) solver_.factor(L_.Aff);
  }
  const std::vector<int>& free_vertex() const { return L_.free_vertex; }
  // The interior of the solution x of A x = rhs (rhs given on the interior) with x = rim_values on the rim.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs, const Eigen::MatrixXd& rim_values) const {
    if (L_.free_count() == 0) return Eigen::MatrixXd(0, rim_values.cols());
    return solver_.solve(rhs - L_.Afx * rim_values);
  }

 private:
  int m_;
  DirichletLaplacian L_;
  SparseSolver solver_;
};

// Poisson: the interior's Laplacian (the template's cotangent weights) equals the guide's while the rim sits on the
// hole: x_f = g_f - A_ff^-1 A_fx (x_b - g_b). The first rows of `guide` are the rim's.
RowMatrixX3d stitch(const TemplateSolve& solve, const RowMatrixX3d& guide, const Eigen::Ref<const RowMatrixX3d>& rim) {
  const Eigen::Index m = rim.rows();
  RowMatrixX3d out = guide;
  out.topRows(m) = rim;
  const std::vector<int>& interior = solve.free_vertex();
  if (interior.empty()) return out;
  const Eigen::MatrixXd moved =
      solve.solve(Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(interior.size()), 3), rim - guide.topRows(m));
  for (size_t i = 0; i < interior.size(); ++i)
    out.row(interior[i]) = guide.row(interior[i]) + moved.row(static_cast<Eigen::Index>(i));
  if (!out.allFinite()) throw std::runtime_error("poisson_cap: the Poisson solve gave non-finite positions");
  return out;
}

// The template over the rim's own outline: the rim projected on its plane, filled at the rim's spacing
// (triangulate_polygon), when that projection is a simple polygon. Its dome is the torsion function (A psi = 1
// inside, 0 on the rim) scaled to its apex, which over a circle is the round template's 1 - |u|^2. A cap built on
// it is a height field over the plane (the stitch moves the interior only along the normal, as the rim differs from
// its projection only along it), so it cannot fold over itself, however long or bent the rim: a round template
// fitted by one similarity folds over a rim much longer than wide or bent out of its plane.
bool outline_cap(const Eigen::Ref<const RowMatrixX3d>& rim, const Eigen::Ref<const RowMatrixX3d>& departure,
                 const RimPlane& plane, double max_apex, double dome_scale, PoissonCap& cap) {
  const Eigen::Index m = rim.rows();
  RowMatrixX2d outline(m, 2);
  double length = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) {
    const Eigen::RowVector3d d = rim.row(k) - plane.centre;
    outline.row(k) << d.dot(plane.e1), d.dot(plane.e2);
    length += (rim.row((k + 1) % m) - rim.row(k)).norm();
  }
  if (!is_simple_polygon(outline)) return false;
  const double area = polygon_signed_area(outline);
  if (!(area > 0.0) || !(length > 0.0)) return false;
  const DiskCap disk = triangulate_polygon(outline, length / static_cast<double>(m));
  const TemplateSolve solve(disk);
  const std::vector<int>& interior = solve.free_vertex();
  const Eigen::MatrixXd torsion =
      solve.solve(Eigen::MatrixXd::Ones(static_cast<Eigen::Index>(interior.size()), 1), Eigen::MatrixXd::Zero(m, 1));
  const double peak = torsion.size() > 0 ? torsion.maxCoeff() : 0.0;
  const double radius = std::sqrt(area / M_PI);
  const double h = dome_height(departure, plane.n, radius, max_apex, dome_scale);
  RowMatrixX3d guide(disk.disk.rows(), 3);
  for (Eigen::Index v = 0; v < disk.disk.rows(); ++v)
    guide.row(v) = plane.centre + disk.disk(v, 0) * plane.e1 + disk.disk(v, 1) * plane.e2;
  if (peak > 0.0)
    for (size_t i = 0; i < interior.size(); ++i)
      guide.row(interior[i]) += h * radius * (torsion(static_cast<Eigen::Index>(i), 0) / peak) * plane.n;
  cap.boundary = static_cast<int>(m);
  cap.bulge = h;
  cap.faces = disk.faces;
  cap.positions = stitch(solve, guide, rim);
  return true;
}

}  // namespace

PoissonCap poisson_cap(const Eigen::Ref<const RowMatrixX3d>& rim, const Eigen::Ref<const RowMatrixX3d>& departure,
                       double max_apex, double dome_scale, CapTemplate shape) {
  const Eigen::Index m = rim.rows();
  if (m < 3) throw std::invalid_argument("poisson_cap: a hole needs at least 3 vertices");
  const RimPlane plane = rim_plane(rim);
  PoissonCap cap;
  try {
    if (shape == CapTemplate::outline && outline_cap(rim, departure, plane, max_apex, dome_scale, cap)) return cap;
  } catch (const std::exception&) {
    // an outline CGAL finds degenerate (coinciding vertices) or a template the solver cannot factor: the round one
  }
  // the round template, fitted by a similarity (also for a rim whose projection crosses itself)
  const DiskCap disk = disk_cap(arc_length_angles(rim));
  const auto [a, t] = fit_similarity(rim, plane, disk);
  const double radius = std::abs(a);
  const double h = dome_height(departure, plane.n, radius, max_apex, dome_scale);
  RowMatrixX3d guide(disk.disk.rows(), 3);
  for (Eigen::Index v = 0; v < disk.disk.rows(); ++v) {
    const std::complex<double> u(disk.disk(v, 0), disk.disk(v, 1)), p = a * u + t;
    guide.row(v) =
        plane.centre + p.real() * plane.e1 + p.imag() * plane.e2 + h * radius * (1.0 - std::norm(u)) * plane.n;
  }
  cap.boundary = static_cast<int>(m);
  cap.bulge = h;
  cap.faces = disk.faces;
  cap.positions = stitch(TemplateSolve(disk), guide, rim);
  return cap;
}

}  // namespace genusmap
