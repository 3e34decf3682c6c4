#include "genusmap/sphere/stereographic_start.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/sphere/punctured_surface.h"
#include "genusmap/sphere/sphere_metrics.h"
#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/fixed_boundary_map.h"

namespace genusmap {

namespace {

// Vertices within this fraction of the path length of halfway count as halfway.
constexpr double kHalfwayBand = 0.05;
// Punctures with at least this many neighbours are preferred (see choose_puncture).
constexpr int kRoundLink = 6;

double corner_angle(const Eigen::Vector3d& at, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = a - at, v = b - at;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Per vertex, the ratio of its largest to its smallest corner angle (infinite if one is 0).
std::vector<double> angle_spread(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F) {
  const Eigen::Index n = V.rows();
  std::vector<double> low(static_cast<size_t>(n), std::numeric_limits<double>::infinity()), high(low.size(), 0.0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = F(f, k);
      const double angle = corner_angle(V.row(v).transpose(), V.row(F(f, (k + 1) % 3)).transpose(),
                                        V.row(F(f, (k + 2) % 3)).transpose());
      low[v] = std::min(low[v], angle);
      high[v] = std::max(high[v], angle);
    }
  std::vector<double> spread(low.size());
  for (size_t v = 0; v < low.size(); ++v)
    spread[v] = low[v] > 0.0 ? high[v] / low[v] : std::numeric_limits<double>::infinity();
  return spread;
}

}  // namespace

int choose_puncture(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                    const SurfaceGraph& graph) {
  const std::array<int, 2> ends = farthest_pair(graph, F.rows() > 0 ? F(0, 0) : 0);
  const ShortestPaths from_a = shortest_paths(graph, {ends[0]}), from_b = shortest_paths(graph, {ends[1]});
  const double length = from_a.distance[ends[1]];
  double best_offset = std::numeric_limits<double>::infinity();
  for (int v = 0; v < graph.vertex_count; ++v)
    best_offset = std::min(best_offset, std::abs(from_a.distance[v] - from_b.distance[v]));
  const std::vector<double> spread = angle_spread(V, F);
  // a link of few vertices makes the disk's boundary a polygon far inside its circle, whose long thin triangles
  // along the chords have circumcircles so large that their chordal triangles on the sphere turn over
  const auto few = [&](int v) { return graph.vertex_edge_start[v + 1] - graph.vertex_edge_start[v] < kRoundLink; };
  int best = -1;
  for (int v = 0; v < graph.vertex_count; ++v) {
    if (graph.vertex_edge_start[v + 1] == graph.vertex_edge_start[v]) continue;  // unused
    if (std::abs(from_a.distance[v] - from_b.distance[v]) > best_offset + kHalfwayBand * length) continue;
    if (best < 0 || std::make_pair(few(v), spread[v]) < std::make_pair(few(best), spread[best])) best = v;
  }
  return best;
}

namespace {

struct PuncturedDisk {
  PuncturedSurface disk;
  SurfaceGraph graph;
  std::vector<int> loop;  // the link, in the disk's boundary orientation
};

PuncturedDisk punctured_disk(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                             const SurfaceGraph& graph, int puncture) {
  if (puncture < 0 || puncture >= graph.vertex_count) throw std::invalid_argument("no such puncture vertex");
  PuncturedDisk d{puncture_surface(V, F, {puncture}), {}, {}};
  d.graph = build_surface_graph(d.disk.V, d.disk.F);
  const std::vector<std::vector<int>> loops = boundary_loops(d.graph);
  if (loops.size() != 1 || euler_characteristic(d.graph) != 1 || face_components(d.graph) != 1)
    throw std::invalid_argument("the surface without the star of vertex " + std::to_string(puncture) +
                                " is not a disk (the surface is not a closed genus-0 surface)");
  d.loop = loops[0];
  return d;
}

// The disk map `uv` (the link counter-clockwise around the origin, at radius about 1) wrapped onto the sphere: scaled
// so the cap the star covers around the pole has the star's share of the sphere's area (the cap over a circle of
// radius R has area 4 pi / (1 + R^2)), then the inverse stereographic projection from the north pole, mirrored in y
// because the projection reverses orientation.
RowMatrixX3d wrap_onto_sphere(const PuncturedDisk& d, const RowMatrixX2d& uv, int puncture, Eigen::Index vertices) {
  const double share = d.disk.removed_area / std::max(d.disk.total_area, std::numeric_limits<double>::min());
  const double R = std::sqrt(std::max(1.0 / std::max(share, 1e-300) - 1.0, 1.0));
  RowMatrixX3d P(vertices, 3);
  P.row(puncture) << 0.0, 0.0, 1.0;
  for (size_t i = 0; i < d.disk.surface.size(); ++i) {
    const double x = R * uv(static_cast<Eigen::Index>(i), 0), y = -R * uv(static_cast<Eigen::Index>(i), 1);
    const double r2 = x * x + y * y;
    P.row(d.disk.surface[i]) << 2.0 * x / (r2 + 1.0), 2.0 * y / (r2 + 1.0), (r2 - 1.0) / (r2 + 1.0);
  }
  return P;
}

// The boundary log scale factors of the conformal map of the punctured surface that extends conformally into the
// removed star, to leading order in the star's size. Near the puncture the sphere map, seen from the plane of the
// stereographic projection, is an inversion of the star's own conformal coordinates: the star, opened flat by
// z = r^a e^{i a phi} (a = 2 pi / its angle sum, r the distance from the puncture), goes to w = 1 / z, whose scale
// |dw/dr| = a r^{-(1 + a)} is the boundary's. Keeping the link's lengths instead (u = 0) turns a star longer one way
// than the other into a polygon long the same way where the inversion makes it long the other way; an error in the
// boundary's shape reaches the whole surface as one shear. The first rings around the puncture, whose scale changes
// several-fold from ring to ring, add a shear of their own, which neither scale removes: the whole-surface
// refinement does (sobolev_refinement.h).
Eigen::VectorXd inversion_scale(const Eigen::Ref<const RowMatrixX3d>& V, const PuncturedDisk& d, int puncture) {
  const Eigen::Vector3d centre = V.row(puncture).transpose();
  double angle_sum = 0.0;
  for (size_t i = 0; i < d.loop.size(); ++i)
    angle_sum += corner_angle(centre, V.row(d.disk.surface[d.loop[i]]).transpose(),
                              V.row(d.disk.surface[d.loop[(i + 1) % d.loop.size()]]).transpose());
  const double a = angle_sum > 0.0 ? 2.0 * M_PI / angle_sum : 1.0;
  Eigen::VectorXd u(static_cast<Eigen::Index>(d.loop.size()));
  for (size_t i = 0; i < d.loop.size(); ++i) {
    const double r = (V.row(d.disk.surface[d.loop[i]]).transpose() - centre).norm();
    u[static_cast<Eigen::Index>(i)] = -(1.0 + a) * std::log(std::max(r, std::numeric_limits<double>::min()));
  }
  return u.array() - u.mean();
}

// The disk map with the link's polygon centred on the origin (its area centroid) and scaled to the unit circle's
// area, as wrap_onto_sphere expects.
RowMatrixX2d centred_on_unit_area(const PuncturedDisk& d, RowMatrixX2d uv) {
  double area = 0.0;
  Eigen::RowVector2d centroid = Eigen::RowVector2d::Zero();
  for (size_t i = 0; i < d.loop.size(); ++i) {
    const Eigen::RowVector2d a = uv.row(d.loop[i]), b = uv.row(d.loop[(i + 1) % d.loop.size()]);
    const double cross = a.x() * b.y() - a.y() * b.x();
    area += 0.5 * cross;
    centroid += (a + b) * cross / 6.0;
  }
  if (!(area > 0.0)) throw std::runtime_error("the conformal disk map reverses the link");
  centroid /= area;
  uv.rowwise() -= centroid;
  uv *= std::sqrt(M_PI / area);
  return uv;
}

}  // namespace

RowMatrixX3d stereographic_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                 const SurfaceGraph& graph, int puncture) {
  const PuncturedDisk d = punctured_disk(V, F, graph, puncture);
  // The link, in the disk's boundary orientation, goes to the circle counter-clockwise at the angles its edges
  // subtend at the removed vertex: the disk map then continues conformally into the removed star.
  const std::vector<int>& loop = d.loop;
  const Eigen::Vector3d centre = V.row(puncture).transpose();
  std::vector<double> turn(loop.size());
  double total_turn = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const int a = d.disk.surface[loop[i]], b = d.disk.surface[loop[(i + 1) % loop.size()]];
    turn[i] = std::max(corner_angle(centre, V.row(a).transpose(), V.row(b).transpose()), 1e-12);
    total_turn += turn[i];
  }
  RowMatrixX2d loop_uv(static_cast<Eigen::Index>(loop.size()), 2);
  double angle = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {
    loop_uv.row(static_cast<Eigen::Index>(i)) << std::cos(angle), std::sin(angle);
    angle += 2.0 * M_PI * turn[i] / total_turn;
  }
  bool symmetric = true;
  const std::vector<std::array<double, 2>> weights = positive_harmonic_weights(d.disk.V, d.disk.F, d.graph, symmetric);
  const RowMatrixX2d uv = fixed_boundary_map(d.graph, loop, loop_uv, weights, symmetric);
  return wrap_onto_sphere(d, uv, puncture, V.rows());
}

RowMatrixX3d conformal_stereographic_start(const Eigen::Ref<const RowMatrixX3d>& V,
                                           const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                           int puncture, const std::vector<int>& vertex_rank) {
  const PuncturedDisk d = punctured_disk(V, F, graph, puncture);
  const BoundaryFirstFlattening bff(d.disk.V, d.disk.F, d.graph, d.loop, 0.0, part_rank(vertex_rank, d.disk.surface));
  // Neither boundary scale is the exact one (that would need the map itself); which is nearer depends on the star:
  // both are one solve with the same factorization, and the sphere shows which.
  RowMatrixX3d best;
  double best_distortion = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& scale : {Eigen::VectorXd(), inversion_scale(V, d, puncture)}) {
    RowMatrixX3d P = wrap_onto_sphere(d, centred_on_unit_area(d, bff.flatten(scale)), puncture, V.rows());
    const double distortion = sphere_distortion(V, F, P).quasi_conformal_mean;
    if (best.size() == 0 || distortion < best_distortion) {
      best.swap(P);
      best_distortion = distortion;
    }
  }
  return best;
}

}  // namespace genusmap
