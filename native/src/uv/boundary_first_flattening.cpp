#include "genusmap/uv/boundary_first_flattening.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "disk_laplacian.h"

namespace genusmap {

struct BoundaryFirstFlattening::Data {
  uv_internal::DiskLaplacian lap;
  std::vector<int> loop;
  std::vector<std::array<int, 2>> edges;  // the graph's edges (for (A u)_B)
  Eigen::VectorXd length;                 // 3D length of boundary edge i: loop[i] -> loop[i + 1]
  Eigen::VectorXd area;                   // per vertex: a third of its triangles' areas
  Eigen::VectorXd u0;                     // interior log scale for u_B = 0
  SparseSolver own;
  const LentFactor* lent = nullptr;  // if set, interior unknown i is row lent_row[i] of its factorization
  std::vector<int> lent_row;
  int n = 0;

  // Solves A_II x = b (one column per right-hand side).
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const {
    if (!lent) return own.solve(b);
    Eigen::MatrixXd placed = Eigen::MatrixXd::Zero(lent->rows, b.cols());
    for (int i = 0; i < interior(); ++i) placed.row(lent_row[i]) = b.row(i);
    const Eigen::MatrixXd x = lent->solver->solve(placed);
    Eigen::MatrixXd out(interior(), b.cols());
    for (int i = 0; i < interior(); ++i) out.row(i) = x.row(lent_row[i]);
    return out;
  }
  // Uses `factor` if it has a distinct row for every interior unknown.
  bool borrow(const LentFactor& factor) {
    if (!factor.solver || factor.row.size() != static_cast<size_t>(n)) return false;
    std::vector<char> used(static_cast<size_t>(factor.rows), 0);
    lent_row.resize(static_cast<size_t>(interior()));
    for (int i = 0; i < interior(); ++i) {
      const int r = factor.row[lap.interior_vertex[i]];
      if (r < 0 || r >= factor.rows || used[r]) return false;
      used[r] = 1;
      lent_row[i] = r;
    }
    lent = &factor;
    return true;
  }
  // Factors A_II, in the order of `vertex_rank` where it ranks every interior unknown distinctly.
  void factor(const std::vector<int>& vertex_rank) {
    own.factor(lap.Aii, vertex_rank.size() == static_cast<size_t>(n) ? ranked_order(vertex_rank, lap.interior_vertex)
                                                                     : std::vector<int>());
  }

  int interior() const { return lap.interior(); }
  int k() const { return static_cast<int>(loop.size()); }
  // Full u (per vertex) from interior values and boundary values.
  Eigen::VectorXd full(const Eigen::VectorXd& interior_u, const Eigen::VectorXd& g) const {
    Eigen::VectorXd u(n);
    for (int i = 0; i < interior(); ++i) u[lap.interior_vertex[i]] = interior_u[i];
    for (int i = 0; i < k(); ++i) u[loop[i]] = g[i];
    return u;
  }
  // Harmonic extension of boundary values g, interior part: A_II h = -A_IB g.
  Eigen::VectorXd extend(const Eigen::VectorXd& g) const {
    if (interior() == 0) return Eigen::VectorXd();
    return solve(-(lap.Aib * g)).col(0);
  }
  // H^T y for the operator g -> full u of the harmonic extension: y_B - A_BI A_II^-1 y_I.
  Eigen::VectorXd extend_transposed(const Eigen::VectorXd& y) const {
    Eigen::VectorXd out(k());
    for (int i = 0; i < k(); ++i) out[i] = y[loop[i]];
    if (interior() == 0) return out;
    Eigen::VectorXd yi(interior());
    for (int i = 0; i < interior(); ++i) yi[i] = y[lap.interior_vertex[i]];
    out -= lap.Aib.transpose() * solve(yi).col(0);
    return out;
  }
};

BoundaryFirstFlattening::BoundaryFirstFlattening(const Eigen::Ref<const RowMatrixX3d>& V,
                                                 const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                                 const std::vector<int>& loop, double clamp,
                                                 const std::vector<int>& vertex_rank, const LentFactor* lent)
    : d_(std::make_unique<Data>()) {
  const int k = static_cast<int>(loop.size());
  if (k < 3) throw std::invalid_argument("boundary first flattening needs a boundary loop of at least 3 vertices");
  Data& d = *d_;
  d.n = graph.vertex_count;
  d.loop = loop;
  // Exact cotangent weights (the conformal structure; clamping would change it) and corner angles.
  d.lap = uv_internal::disk_laplacian(V, F, graph, loop, clamp);
  d.edges = graph.edge_vertices;
  d.length.resize(k);
  for (int i = 0; i < k; ++i) d.length[i] = (V.row(loop[(i + 1) % k]) - V.row(loop[i])).norm();
  d.area = Eigen::VectorXd::Zero(d.n);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p0 = V.row(F(f, 0)), p1 = V.row(F(f, 1)), p2 = V.row(F(f, 2));
    const double third = (p1 - p0).cross(p2 - p0).norm() / 6.0;
    for (int c = 0; c < 3; ++c) d.area[F(f, c)] += third;
  }
  // Scale factor inside for u_B = 0: A_II u_I = -K_I.
  d.u0 = Eigen::VectorXd::Zero(d.interior());
  if (d.interior() > 0) {
    if (!lent || !d.borrow(*lent)) d.factor(vertex_rank);
    d.u0 = d.solve(-d.lap.interior_curvature()).col(0);
  }
}

BoundaryFirstFlattening::~BoundaryFirstFlattening() = default;

Eigen::VectorXd BoundaryFirstFlattening::area_balanced_scale(int iterations) const {
  const Data& d = *d_;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(d.k());
  const double total = d.area.sum();
  if (iterations <= 0 || d.interior() == 0 || !(total > 0.0)) return g;
  // The area-weighted variance of u times the area is u^T N u with N = W - a a^T / |a| (W = diag a).
  auto N = [&](const Eigen::VectorXd& u) -> Eigen::VectorXd {
    return d.area.cwiseProduct(u) - d.area * (d.area.dot(u) / total);
  };
  auto normal = [&](const Eigen::VectorXd& p) {  // H^T N H p
    return d.extend_transposed(N(d.full(d.extend(p), p)));
  };
  // Normal equations H^T N H g = -H^T N u0 (u0 full, zero on the boundary); constants are their null space, which
  // the right-hand side is orthogonal to, so conjugate gradients from 0 stay well defined.
  Eigen::VectorXd r = -d.extend_transposed(N(d.full(d.u0, g)));
  Eigen::VectorXd p = r;
  double rr = r.squaredNorm();
  const double rr0 = rr;
  for (int it = 0; it < iterations && rr > 1e-20 * rr0 && rr > 0.0; ++it) {
    const Eigen::VectorXd q = normal(p);
    const double curvature = p.dot(q);
    if (!(curvature > 0.0)) break;
    const double alpha = rr / curvature;
    g += alpha * p;
    r -= alpha * q;
    const double next = r.squaredNorm();
    p = r + (next / rr) * p;
    rr = next;
  }
  if (!g.allFinite()) return Eigen::VectorXd::Zero(d.k());
  return g;
}

RowMatrixX2d BoundaryFirstFlattening::flatten(const Eigen::VectorXd& boundary_scale) const {
  const Data& d = *d_;
  const int k = d.k(), interior = d.interior();
  if (boundary_scale.size() != 0 && boundary_scale.size() != k)
    throw std::invalid_argument("boundary_scale needs one value per boundary vertex");
  const Eigen::VectorXd g = boundary_scale.size() == k ? boundary_scale : Eigen::VectorXd::Zero(k);
  const bool zero = g.isZero(0.0);
  // u = u0 + H g, then (A u)_B from the edge weights.
  Eigen::VectorXd u_interior = d.u0;
  if (!zero && interior > 0) u_interior += d.extend(g);
  const Eigen::VectorXd u = d.full(u_interior, g);
  Eigen::VectorXd Au = Eigen::VectorXd::Zero(d.n);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const auto [a, b] = d.edges[e];
    const double flow = d.lap.weight[e] * (u[a] - u[b]);
    Au[a] += flow;
    Au[b] -= flow;
  }
  // Boundary curve: edge i runs loop[i] -> loop[i+1] with direction angle phi_i, the sum of the new turning angles
  // k~_j = k_j + (A u)_j up to i (measured from edge 0), and length e^{(u_i + u_{i+1}) / 2} l_i; then the least
  // change (in the 1/l-weighted norm) that closes the polygon.
  Eigen::VectorXd length(k);
  Eigen::Matrix2Xd T(2, k);
  double phi = 0.0;
  for (int i = 0; i < k; ++i) {
    if (i > 0) phi += (M_PI - d.lap.angle_sum[d.loop[i]]) + Au[d.loop[i]];
    length[i] = std::exp(0.5 * (g[i] + g[(i + 1) % k])) * d.length[i];
    T(0, i) = std::cos(phi);
    T(1, i) = std::sin(phi);
  }
  const Eigen::Matrix2d G = T * length.asDiagonal() * T.transpose();
  const Eigen::Vector2d gap = T * length;
  const Eigen::Vector2d lambda = G.ldlt().solve(gap);
  Eigen::VectorXd closed = length - length.asDiagonal() * (T.transpose() * lambda);
  for (int i = 0; i < k; ++i) closed[i] = std::max(closed[i], 1e-3 * length[i]);
  Eigen::MatrixX2d boundary(k, 2);
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  for (int i = 0; i < k; ++i) {
    boundary.row(i) = point.transpose();
    point += closed[i] * T.col(i);
  }
  // Harmonic extension inside: A_II x_I = -A_IB x_B.
  RowMatrixX2d uv(d.n, 2);
  for (int i = 0; i < k; ++i) uv.row(d.loop[i]) = boundary.row(i);
  if (interior > 0) {
    const Eigen::MatrixXd x = d.solve(-(d.lap.Aib * boundary));
    for (int i = 0; i < interior; ++i) uv.row(d.lap.interior_vertex[i]) = x.row(i);
  }
  if (!uv.allFinite()) throw std::runtime_error("boundary first flattening produced non-finite coordinates");
  return uv;
}

RowMatrixX2d boundary_first_flattening(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, double clamp) {
  return BoundaryFirstFlattening(V, F, graph, loop, clamp).flatten();
}

}  // namespace genusmap
