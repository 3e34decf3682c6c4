#include "genusmap/sphere/cylinder_start.h"

#include <Eigen/Geometry>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/geometry/triangle_kernels.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/sphere/punctured_surface.h"
#include "genusmap/uv/fixed_boundary_map.h"

namespace genusmap {

namespace {

// The face on the left of the directed edge from -> to (the face that runs from -> to), or -1.
int left_face(const SurfaceGraph& graph, int from, int to) {
  const int e = find_edge(graph, from, to);
  if (e < 0) return -1;
  return graph.edge_faces[e][graph.edge_vertices[e][0] == from ? 0 : 1];
}

int third_vertex(const Eigen::Ref<const RowMatrixX3i>& F, int f, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (F(f, k) != a && F(f, k) != b) return F(f, k);
  return -1;
}

// Per face and corner, 1 where the corner lies on the path and the face on the path's right: on the surface cut
// open along the path those corners use the far copy of the vertex, whose angle is 2 pi more. Around each inner path
// vertex the faces from the outgoing edge counter-clockwise to the incoming one are on the left; the rest of its
// star on the right.
std::vector<std::array<char, 3>> right_side_corners(const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                                    const std::vector<int>& path) {
  std::vector<std::array<char, 3>> offset(static_cast<size_t>(F.rows()), {0, 0, 0});
  std::vector<char> left(static_cast<size_t>(F.rows()), 0);
  for (size_t k = 1; k + 1 < path.size(); ++k) {
    const int g = path[k], next = path[k + 1], previous = path[k - 1];
    std::vector<int> left_faces;
    for (int out = next, guard = 0; out != previous && guard <= graph.vertex_count; ++guard) {
      const int f = left_face(graph, g, out);
      if (f < 0) throw std::invalid_argument("the pole-to-pole path runs along a hole");
      left_faces.push_back(f);
      out = third_vertex(F, f, g, out);
    }
    for (int f : left_faces) left[f] = 1;
    for (int s = graph.vertex_edge_start[g]; s < graph.vertex_edge_start[g + 1]; ++s) {
      const int e = graph.vertex_edges[s];
      for (int f : graph.edge_faces[e]) {
        if (f < 0 || left[f]) continue;
        for (int c = 0; c < 3; ++c)
          if (F(f, c) == g) offset[f][c] = 1;
      }
    }
    for (int f : left_faces) left[f] = 0;
  }
  return offset;
}

// The angle around the annulus: per vertex i, sum_j w_ij (theta_i - theta_j) = sum_j w_ij c_ij with c_ij the jump of
// 2 pi across the path from i to j (theta on the surface cut open along the path is single-valued), natural
// conditions on the links. Per vertex the right-hand side sum_j w_ij c_ij.
Eigen::VectorXd angle_rhs(const PuncturedSurface& annulus, const SurfaceGraph& graph,
                          const std::vector<std::array<char, 3>>& offset,
                          const std::vector<std::array<double, 2>>& weight) {
  // Per edge, the jump of theta from its first to its second vertex, read from a face on it.
  std::vector<double> jump(static_cast<size_t>(graph.edge_count()), 0.0);
  for (Eigen::Index f = 0; f < annulus.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = graph.face_edges[f][k];
      const double d = 2.0 * M_PI * (offset[f][(k + 1) % 3] - offset[f][k]);
      jump[e] = graph.edge_vertices[e][0] == annulus.F(f, k) ? d : -d;
    }
  Eigen::VectorXd b = Eigen::VectorXd::Zero(graph.vertex_count);
  for (int e = 0; e < graph.edge_count(); ++e)
    for (int side = 0; side < 2; ++side)
      b[graph.edge_vertices[e][side]] += weight[e][side] * (side == 0 ? jump[e] : -jump[e]);
  return b;
}

// The angle with asymmetric weights, theta pinned to 0 at vertex 0 (sparse LU).
Eigen::VectorXd annulus_angle_lu(const SurfaceGraph& graph, const std::vector<std::array<double, 2>>& weight,
                                 const Eigen::VectorXd& rhs) {
  const int n = graph.vertex_count - 1;  // unknowns: every vertex but the pinned vertex 0, as vertex - 1
  std::vector<Eigen::Triplet<double>> entries;
  for (int e = 0; e < graph.edge_count(); ++e)
    for (int side = 0; side < 2; ++side) {
      const int i = graph.edge_vertices[e][side], j = graph.edge_vertices[e][1 - side];
      if (i == 0) continue;
      entries.emplace_back(i - 1, i - 1, weight[e][side]);
      if (j != 0) entries.emplace_back(i - 1, j - 1, -weight[e][side]);
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw std::runtime_error("the annulus angle system is singular");
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(graph.vertex_count);
  theta.tail(n) = lu.solve(rhs.tail(n));
  return theta;
}

// Height u (0 on the south link, 1 on the north link, harmonic between) and angle theta (pinned to 0 at vertex 0)
// with symmetric weights, from one factorization. u's system is the Laplacian on the vertices off the links; theta's
// is the Laplacian on every vertex but a pinned one, and with a link vertex pinned its leading block is u's matrix.
// So theta comes by block elimination: x = A^-1 (b_I - B y), S y = b_L - B^T A^-1 b_I with S = C - B^T A^-1 B over
// the k other link vertices (k + 1 right-hand sides through u's factorization, instead of a second factorization),
// then shifted by a constant to be 0 at vertex 0.
std::array<Eigen::VectorXd, 2> annulus_coordinates(const SurfaceGraph& graph, const std::vector<int>& links,
                                                   const std::vector<double>& link_values,
                                                   const std::vector<std::array<double, 2>>& weight,
                                                   const Eigen::VectorXd& rhs, const std::vector<int>& vertex_rank) {
  const int n = graph.vertex_count;
  std::vector<double> w(weight.size());
  for (size_t e = 0; e < weight.size(); ++e) w[e] = weight[e][0];
  // A = Aff (off the links), B = Afx without the pinned links[0]'s column, C the other links' block of the Laplacian
  const DirichletLaplacian d = dirichlet_laplacian(graph, w, links);
  const int unknowns = d.free_count(), others = static_cast<int>(links.size()) - 1;
  const Eigen::SparseMatrix<double> B = d.Afx.rightCols(others);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(others, others);
  for (int k = 0; k < others; ++k) {
    const int v = links[static_cast<size_t>(k) + 1];
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
      const int e = graph.vertex_edges[j], other = d.fixed_position[graph.other_vertex(e, v)];
      C(k, k) += w[e];
      if (other > 0) C(k, other - 1) -= w[e];
    }
  }
  const Eigen::Map<const Eigen::VectorXd> g(link_values.data(), static_cast<Eigen::Index>(link_values.size()));
  Eigen::MatrixXd right(unknowns, others + 2);  // u's right-hand side, b_I, B
  right.col(0) = -(d.Afx * g);
  for (int i = 0; i < unknowns; ++i) right(i, 1) = rhs[d.free_vertex[i]];
  right.rightCols(others) = Eigen::MatrixXd(B);
  Eigen::MatrixXd x(unknowns, others + 2);  // u, A^-1 b_I, A^-1 B
  if (unknowns > 0) {                       // (none where every annulus vertex is on a link: an icosahedron)
    SparseSolver solver;                    // symmetric weights: A is symmetric positive definite
    solver.factor(d.Aff, ranked_order(vertex_rank, d.free_vertex));
    x = solver.solve(right);
  }
  Eigen::VectorXd b_link(others);
  for (int k = 0; k < others; ++k) b_link[k] = rhs[links[static_cast<size_t>(k) + 1]];
  const Eigen::MatrixXd S = C - Eigen::MatrixXd(B.transpose() * x.rightCols(others));
  const Eigen::VectorXd y = S.ldlt().solve(b_link - B.transpose() * x.col(1));
  const Eigen::VectorXd inner = x.col(1) - x.rightCols(others) * y;
  Eigen::VectorXd u(n), theta(n);
  for (int v = 0; v < n; ++v) {
    const int i = d.index[v], k = d.fixed_position[v];
    u[v] = i >= 0 ? x(i, 0) : link_values[static_cast<size_t>(k)];
    theta[v] = i >= 0 ? inner[i] : k > 0 ? y[k - 1] : 0.0;
  }
  theta.array() -= theta[0];
  if (!u.allFinite() || !theta.allFinite()) throw std::runtime_error("the annulus coordinates are not finite");
  return {u, theta};
}

// Per vertex the latitude z in (-1, 1): -1 plus twice the share of the surface's area at smaller u (each vertex
// holding a third of its triangles' area, half of it counted below the vertex itself). Vertices whose heights differ
// from the lowest of them by no more than rounding (a ring of a symmetric mesh, a link) count as one: they share one
// latitude, with half of their joint area below it.
Eigen::VectorXd equal_area_latitude(const PuncturedSurface& annulus, const Eigen::VectorXd& u, double below,
                                    double total) {
  const Eigen::Index n = u.size();
  Eigen::VectorXd mass = Eigen::VectorXd::Zero(n), z(n);
  if (n == 0) return z;
  for (Eigen::Index f = 0; f < annulus.F.rows(); ++f) {
    const double a =
        triangle_area(annulus.V.row(annulus.F(f, 0)).transpose(), annulus.V.row(annulus.F(f, 1)).transpose(),
                      annulus.V.row(annulus.F(f, 2)).transpose());
    for (int k = 0; k < 3; ++k) mass[annulus.F(f, k)] += a / 3.0;
  }
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return u[a] < u[b]; });
  constexpr double kTied = 1e-12;  // heights equal but for rounding (u runs from 0 to 1)
  double accumulated = below;
  for (size_t first = 0; first < order.size();) {
    size_t last = first + 1;  // the tied run order[first .. last)
    double run = mass[order[first]];
    while (last < order.size() && u[order[last]] - u[order[first]] <= kTied) run += mass[order[last++]];
    const double latitude = -1.0 + 2.0 * (accumulated + 0.5 * run) / total;
    for (size_t k = first; k < last; ++k) z[order[k]] = latitude;
    accumulated += run;
    first = last;
  }
  return z;
}

// A link vertex with only one face of the annulus (a vertex of degree 3 beside a pole) lies inside the pole's
// triangle fan: its face's other two corners are its neighbours on the link, and the face lies between the link edge
// joining them and the pole. On the link's latitude it would fold that face over the edge: it goes half way to the
// pole instead.
void lower_ear_tips(const PuncturedSurface& annulus, const Eigen::VectorXd& u, Eigen::VectorXd& z) {
  const Eigen::Index n = u.size();
  std::vector<int> faces(static_cast<size_t>(n), 0);
  for (Eigen::Index f = 0; f < annulus.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++faces[annulus.F(f, k)];
  for (Eigen::Index v = 0; v < n; ++v) {
    if (faces[v] != 1 || (u[v] != 0.0 && u[v] != 1.0)) continue;  // the links' heights, exactly (Dirichlet values)
    const double pole = u[v] == 0.0 ? -1.0 : 1.0;
    z[v] = 0.5 * (z[v] + pole);
  }
}

}  // namespace

RowMatrixX3d cylinder_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                            const SurfaceGraph& graph, std::array<int, 2> poles, const std::vector<int>& vertex_rank) {
  const ShortestPaths from_south = shortest_paths(graph, {poles[0]}, std::vector<double>(graph.edge_count(), 1.0));
  if (!(from_south.distance[poles[1]] >= 3.0))
    throw std::invalid_argument("the poles of a cylinder start must be at least three edges apart");
  std::vector<int> path = from_south.path_to_source(poles[1]);
  std::reverse(path.begin(), path.end());  // south pole ... north pole
  const std::vector<std::array<char, 3>> offset = right_side_corners(F, graph, path);

  const PuncturedSurface annulus = puncture_surface(V, F, {poles[0], poles[1]});
  const SurfaceGraph annulus_graph = build_surface_graph(annulus.V, annulus.F);
  if (boundary_loops(annulus_graph).size() != 2 || euler_characteristic(annulus_graph) != 0 ||
      face_components(annulus_graph) != 1)
    throw std::invalid_argument("the surface without its poles' stars is not an annulus");
  // The kept faces in the surface's numbering, to carry the corner offsets over.
  std::vector<std::array<char, 3>> annulus_offset;
  annulus_offset.reserve(static_cast<size_t>(annulus.F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (annulus.local[F(f, 0)] >= 0 && annulus.local[F(f, 1)] >= 0 && annulus.local[F(f, 2)] >= 0)
      annulus_offset.push_back(offset[f]);

  // Height: harmonic from the south link (0) to the north link (1).
  std::vector<int> links;
  std::vector<double> values;
  for (int s = 0; s < 2; ++s)
    for (int k = graph.vertex_edge_start[poles[s]]; k < graph.vertex_edge_start[poles[s] + 1]; ++k) {
      links.push_back(annulus.local[graph.other_vertex(graph.vertex_edges[k], poles[s])]);
      values.push_back(static_cast<double>(s));
    }
  bool symmetric = true;
  const std::vector<std::array<double, 2>> weight =
      positive_harmonic_weights(annulus.V, annulus.F, annulus_graph, symmetric);
  const Eigen::VectorXd rhs = angle_rhs(annulus, annulus_graph, annulus_offset, weight);
  Eigen::VectorXd u, theta;
  if (symmetric) {
    auto coordinates =
        annulus_coordinates(annulus_graph, links, values, weight, rhs, part_rank(vertex_rank, annulus.surface));
    u = std::move(coordinates[0]);
    theta = std::move(coordinates[1]);
  } else {
    RowMatrixX2d link_values = RowMatrixX2d::Zero(static_cast<Eigen::Index>(links.size()), 2);
    for (size_t k = 0; k < links.size(); ++k) link_values(static_cast<Eigen::Index>(k), 0) = values[k];
    u = fixed_boundary_map(annulus_graph, links, link_values, weight, symmetric).col(0);
    theta = annulus_angle_lu(annulus_graph, weight, rhs);
  }

  // The south star's area lies below every annulus vertex.
  double south_area = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (F(f, 0) == poles[0] || F(f, 1) == poles[0] || F(f, 2) == poles[0])
      south_area += triangle_area(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose());
  Eigen::VectorXd z = equal_area_latitude(annulus, u, south_area, annulus.total_area);
  lower_ear_tips(annulus, u, z);
  RowMatrixX3d P(V.rows(), 3);
  P.row(poles[0]) << 0.0, 0.0, -1.0;
  P.row(poles[1]) << 0.0, 0.0, 1.0;
  for (size_t i = 0; i < annulus.surface.size(); ++i) {
    const double r = std::sqrt(std::max(0.0, 1.0 - z[i] * z[i]));
    P.row(annulus.surface[i]) << r * std::cos(theta[i]), r * std::sin(theta[i]), z[i];
  }
  // theta's sense follows the side the path's jump was put on: mirror if that made the map reverse orientation.
  double signed_volume = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) signed_volume += P.row(F(f, 0)).dot(P.row(F(f, 1)).cross(P.row(F(f, 2))));
  if (signed_volume < 0.0) P.col(1) = -P.col(1);
  return P;
}

}  // namespace genusmap
