// The uv module on real meshes: every chart a verified disk, no flipped triangle, no overlap, the distortion
// thresholds of the Unwrap issue, and the pieces (boundary maps, metrics, overlap tests, packer) on cases with known
// answers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/topology/graph_components.h"
#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/boundary_map.h"
#include "genusmap/uv/conformal_map.h"
#include "genusmap/uv/distortion_cones.h"
#include "genusmap/uv/fixed_boundary_map.h"
#include "genusmap/uv/pack_charts.h"
#include "genusmap/uv/symmetric_dirichlet.h"
#include "genusmap/uv/unwrap.h"
#include "genusmap/uv/uv_metrics.h"
#include "genusmap/uv/uv_overlaps.h"
#include "test_support.h"
#include "uv/kept_hole_seams.h"

namespace genusmap {
namespace {

using test::analyse_file;

// Signed doubled area of UV triangle t (per-vertex UVs).
double signed_area(const RowMatrixX3i& F, const RowMatrixX2d& uv, Eigen::Index t) {
  const Eigen::RowVector2d a = uv.row(F(t, 0)), b = uv.row(F(t, 1)), c = uv.row(F(t, 2));
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

int flips(const RowMatrixX3i& F, const RowMatrixX2d& uv) {
  int n = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) n += !(signed_area(F, uv, t) > 0.0);
  return n;
}

// A width x height grid of the plane (z = 0), each cell split into two counter-clockwise triangles.
void grid(int width, int height, RowMatrixX3d& V, RowMatrixX3i& F) {
  V.resize((width + 1) * (height + 1), 3);
  for (int j = 0; j <= height; ++j)
    for (int i = 0; i <= width; ++i) V.row(j * (width + 1) + i) << double(i) / width, double(j) / height, 0.0;
  F.resize(2 * width * height, 3);
  int f = 0;
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i) {
      const int a = j * (width + 1) + i, b = a + 1, c = a + width + 2, d = a + width + 1;
      F.row(f++) << a, b, c;
      F.row(f++) << a, c, d;
    }
}

struct Disk {
  RowMatrixX3d V;
  RowMatrixX3i F;
  SurfaceGraph graph;
  std::vector<int> loop;
};

Disk camelhead() {
  const auto a = analyse_file("camelhead.off");
  Disk d{a.mesh.positions, a.mesh.surface.faces, {}, {}};
  d.graph = build_surface_graph(d.V, d.F);
  d.loop = boundary_loops(d.graph).at(0);
  return d;
}

TEST(BoundaryMap, CircleIsCounterClockwiseWithArcLengthSpacing) {
  RowMatrixX3d V(4, 3);
  V << 0, 0, 0, 3, 0, 0, 3, 1, 0, 0, 1, 0;  // perimeter 8
  const RowMatrixX2d uv = map_boundary(V, {0, 1, 2, 3}, BoundaryShape::circle, BoundarySpacing::arc_length);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(uv.row(i).norm(), 1.0, 1e-12);
  const double angle1 = std::atan2(uv(1, 1), uv(1, 0));
  EXPECT_NEAR(angle1, 2.0 * M_PI * 3.0 / 8.0, 1e-12);  // the first edge is 3/8 of the length
  const RowMatrixX2d square = map_boundary(V, {0, 1, 2, 3}, BoundaryShape::square, BoundarySpacing::uniform);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(square.row(i).cwiseAbs().maxCoeff(), 1.0, 1e-12);
  EXPECT_THROW(map_boundary(V, {0, 1}, BoundaryShape::circle, BoundarySpacing::uniform), std::invalid_argument);
}

TEST(FixedBoundaryMap, TutteMeanValueAndHarmonicAreBijectiveOnCamelhead) {
  const Disk d = camelhead();
  const RowMatrixX2d circle = map_boundary(d.V, d.loop, BoundaryShape::circle, BoundarySpacing::arc_length);
  for (InteriorWeights w : {InteriorWeights::uniform, InteriorWeights::mean_value, InteriorWeights::cotan}) {
    const RowMatrixX2d uv = fixed_boundary_map(d.V, d.F, d.graph, d.loop, circle, w);
    EXPECT_EQ(flips(d.F, uv), 0) << to_string(w);
    EXPECT_FALSE(boundary_self_intersects(uv, d.loop)) << to_string(w);
    EXPECT_TRUE(uv.allFinite());
    for (size_t i = 0; i < d.loop.size(); ++i) EXPECT_NEAR(uv.row(d.loop[i]).norm(), 1.0, 1e-12);
  }
}

TEST(ConformalMap, ReproducesADevelopableSurfaceUpToSimilarity) {
  RowMatrixX3d P;
  RowMatrixX3i F;
  grid(24, 12, P, F);
  RowMatrixX3d V(P.rows(), 3);  // roll the 1 x 1 sheet onto a cylinder of radius 1: an isometry
  for (Eigen::Index v = 0; v < P.rows(); ++v) V.row(v) << std::cos(P(v, 0) * 2), std::sin(P(v, 0) * 2), P(v, 1);
  const SurfaceGraph g = build_surface_graph(V, F);
  const std::vector<int> loop = boundary_loops(g).at(0);
  for (int method = 0; method < 2; ++method) {
    const RowMatrixX2d uv = method == 0 ? conformal_map(V, F, g, loop) : boundary_first_flattening(V, F, g, loop);
    const UVMetrics m = uv_metrics(V, F, corner_uv(F, uv), VectorXi::Zero(F.rows()));
    EXPECT_EQ(m.flipped, 0);
    EXPECT_LT(m.quasi_conformal_mean, 1.01) << method;
    EXPECT_LT(m.symmetric_dirichlet, 4.05) << method;  // the cylinder's developed chord lengths differ slightly
  }
}

TEST(Metrics, KnownMaps) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  grid(4, 4, V, F);
  RowMatrixX2d identity = V.leftCols(2);
  UVMetrics m = uv_metrics(V, F, corner_uv(F, identity), VectorXi::Zero(F.rows()));
  EXPECT_EQ(m.flipped, 0);
  EXPECT_NEAR(m.quasi_conformal_mean, 1.0, 1e-12);
  EXPECT_NEAR(m.symmetric_dirichlet, 4.0, 1e-12);
  EXPECT_NEAR(m.l2_stretch, 1.0, 1e-12);
  // u = 2x, v = y: after scaling to equal area s = (sqrt2, 1/sqrt2): QC 2, SD 2 + 1/2 + 1/2 + 2 = 5
  RowMatrixX2d stretched = identity;
  stretched.col(0) *= 2.0;
  m = uv_metrics(V, F, corner_uv(F, stretched), VectorXi::Zero(F.rows()));
  EXPECT_NEAR(m.quasi_conformal_mean, 2.0, 1e-12);
  EXPECT_NEAR(m.symmetric_dirichlet, 5.0, 1e-12);
  EXPECT_NEAR(m.l2_stretch, std::sqrt(0.5 * (0.5 + 2.0)), 1e-12);
  // mirror: every triangle flipped
  RowMatrixX2d mirrored = identity;
  mirrored.col(0) *= -1.0;
  m = uv_metrics(V, F, corner_uv(F, mirrored), VectorXi::Zero(F.rows()));
  EXPECT_EQ(m.flipped, F.rows());
  EXPECT_NEAR(m.symmetric_dirichlet, 4.0, 1e-12);  // measured as its mirror image: flips do not hide distortion
}

TEST(Overlaps, CountsIntersectingPairsNotNeighbours) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  grid(6, 6, V, F);
  const RowMatrixX2d uv = V.leftCols(2);
  CornerUV corners = corner_uv(F, uv);
  VectorXi chart = VectorXi::Zero(F.rows());
  EXPECT_EQ(count_uv_overlaps(corners, chart).pairs, 0);
  // move one interior vertex across its neighbours: the triangles around it fold over
  RowMatrixX2d folded = uv;
  const int v = 3 * 7 + 3;
  folded(v, 0) += 0.4;
  corners = corner_uv(F, folded);
  EXPECT_GT(count_uv_overlaps(corners, chart).pairs, 0);
  // the same folded triangles in two different charts do not count against each other
  CornerUV two(2, 6);
  two << 0, 0, 1, 0, 0, 1, 0.2, 0.2, 1.2, 0.2, 0.2, 1.2;
  VectorXi same(2), different(2);
  same << 0, 0;
  different << 0, 1;
  EXPECT_EQ(count_uv_overlaps(two, same).pairs, 1);
  EXPECT_EQ(count_uv_overlaps(two, different).pairs, 0);
}

TEST(Overlaps, BoundarySelfIntersection) {
  RowMatrixX2d uv(4, 2);
  uv << 0, 0, 1, 0, 1, 1, 0, 1;
  EXPECT_FALSE(boundary_self_intersects(uv, {0, 1, 2, 3}));
  EXPECT_TRUE(boundary_self_intersects(uv, {0, 2, 1, 3}));  // a bow tie
}

TEST(Overlaps, BijectiveDiskMapCertificateAgreesWithThePairTest) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  grid(8, 8, V, F);
  const std::vector<int> loop = boundary_loops(build_surface_graph(V, F)).at(0);
  RowMatrixX2d uv = V.leftCols(2);
  const VectorXi one = VectorXi::Zero(F.rows());
  EXPECT_TRUE(is_bijective_disk_map(F, uv, loop));
  EXPECT_EQ(count_uv_overlaps(corner_uv(F, uv), one).pairs, 0);
  // a mirror image: every triangle flipped
  RowMatrixX2d mirrored = uv;
  mirrored.col(0) *= -1.0;
  EXPECT_FALSE(is_bijective_disk_map(F, mirrored, loop));
  // one interior vertex pushed across its neighbours: flipped triangles, and the pair test finds overlaps
  RowMatrixX2d folded = uv;
  folded.row(4 * 9 + 4) << 0.9, 0.9;
  EXPECT_FALSE(is_bijective_disk_map(F, folded, loop));
  EXPECT_GT(count_uv_overlaps(corner_uv(F, folded), one).pairs, 0);
  // a collapsed triangle is not a bijection either
  RowMatrixX2d collapsed = uv;
  collapsed.row(F(0, 2)) = collapsed.row(F(0, 0));
  EXPECT_FALSE(is_bijective_disk_map(F, collapsed, loop));
}

TEST(Refine, CamelheadMeetsTheIssueThresholdsWithoutFlips) {
  const Disk d = camelhead();
  const RowMatrixX2d circle = map_boundary(d.V, d.loop, BoundaryShape::circle, BoundarySpacing::arc_length);
  const RowMatrixX2d start = fixed_boundary_map(d.V, d.F, d.graph, d.loop, circle, InteriorWeights::cotan);
  RefineOptions options;
  const RefineResult r = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, start, options);
  EXPECT_EQ(flips(d.F, r.uv), 0);
  EXPECT_FALSE(boundary_self_intersects(r.uv, d.loop));
  EXPECT_LT(r.energy, r.initial_energy);
  const UVMetrics m = uv_metrics(d.V, d.F, corner_uv(d.F, r.uv), VectorXi::Zero(d.F.rows()));
  EXPECT_EQ(m.flipped, 0);
  EXPECT_EQ(m.overlaps, 0);
  EXPECT_LE(m.symmetric_dirichlet, 60.0);
  EXPECT_NEAR(m.symmetric_dirichlet, r.energy, 0.05 * r.energy);  // the metric and the optimised energy agree
  RowMatrixX2d mirrored = start;                                  // every triangle flipped: not a valid start
  mirrored.col(0) *= -1.0;
  EXPECT_THROW(refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, mirrored, options), std::invalid_argument);
}

TEST(Refine, IsotropicProxyFirstEndsAtTheSameEnergy) {
  const Disk d = camelhead();
  const RowMatrixX2d circle = map_boundary(d.V, d.loop, BoundaryShape::circle, BoundarySpacing::arc_length);
  const RowMatrixX2d start = fixed_boundary_map(d.V, d.F, d.graph, d.loop, circle, InteriorWeights::uniform);
  RefineOptions options;
  options.isotropic_first = false;
  const RefineResult full = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, start, options);
  options.isotropic_first = true;
  const RefineResult mixed = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, start, options);
  EXPECT_EQ(full.isotropic_iterations, 0);
  EXPECT_GT(mixed.isotropic_iterations, 0);
  EXPECT_LT(mixed.isotropic_iterations, mixed.iterations);  // the full proxy finishes
  for (const RefineResult* r : {&full, &mixed}) {
    EXPECT_EQ(flips(d.F, r->uv), 0);
    EXPECT_FALSE(boundary_self_intersects(r->uv, d.loop));
    EXPECT_LT(r->energy, 0.1 * r->initial_energy);
  }
  EXPECT_NEAR(mixed.energy, full.energy, 0.02 * full.energy);
  options.target_energy = 0.5 * (mixed.initial_energy + mixed.energy);  // a target stops it early
  const RefineResult early = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, start, options);
  EXPECT_EQ(early.stop, RefineStop::target_reached);
  EXPECT_LE(early.energy, options.target_energy);
  EXPECT_LT(early.iterations, mixed.iterations);
  options.target_energy = 2.0 * mixed.initial_energy;  // already there: nothing to do
  const RefineResult none = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, start, options);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.stop, RefineStop::target_reached);
}

TEST(Refine, CancelledByProgress) {
  const Disk d = camelhead();
  const RowMatrixX2d circle = map_boundary(d.V, d.loop, BoundaryShape::circle, BoundarySpacing::arc_length);
  const RowMatrixX2d start = fixed_boundary_map(d.V, d.F, d.graph, d.loop, circle, InteriorWeights::uniform);
  RefineOptions options;
  int calls = 0;
  options.progress = [&](double, const std::string&) { return ++calls < 3; };
  EXPECT_THROW(refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, start, options), Cancelled);
  EXPECT_EQ(calls, 3);
}

TEST(Pack, ChartsLandInsideTheUnitSquareWithoutTouching) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  grid(3, 3, V, F);
  // three copies of the grid as three charts of different sizes
  RowMatrixX2d uv(3 * V.rows(), 2);
  RowMatrixX3i all(3 * F.rows(), 3);
  VectorXi chart(uv.rows());
  for (int c = 0; c < 3; ++c) {
    uv.middleRows(c * V.rows(), V.rows()) = V.leftCols(2) * (c + 1.0);
    all.middleRows(c * F.rows(), F.rows()) = F.array() + static_cast<int>(c * V.rows());
    chart.segment(c * V.rows(), V.rows()).setConstant(c);
  }
  const double efficiency = pack_charts(uv, all, chart, 0.01);
  EXPECT_GT(efficiency, 0.2);
  EXPECT_LE(efficiency, 1.0);
  EXPECT_GE(uv.minCoeff(), 0.0);
  EXPECT_LE(uv.maxCoeff(), 1.0 + 1e-12);
  EXPECT_EQ(flips(all, uv), 0);  // packing turns charts, never mirrors them
  CornerUV corners = corner_uv(all, uv);
  VectorXi one_chart = VectorXi::Zero(all.rows());  // as if a single chart: any overlap between charts shows
  EXPECT_EQ(count_uv_overlaps(corners, one_chart).pairs, 0);
}

// Each chart's topology as its output UVs show it, not as its report says: within a chart, corners with the same UV
// are one vertex (a bijective map gives distinct vertices distinct UVs), so the seams and the mesh's holes are the
// boundary. Counted here, without the library: per piece (faces joined across edges; a chart that keeps holes can
// fall into pieces that touch at single vertices), chi = V - E + F and the boundary loops, where a boundary vertex
// of degree 2k (the boundary touching itself, enclosing a hole) adds k - 1 loops. Every piece is genus 0
// (chi = 2 - loops, loops >= 1); unless holes are kept inside the charts, a chart is one piece with one loop.
void expect_uv_charts_genus_zero(const UnwrapResult& r, const std::vector<char>& kept, bool holes_kept) {
  std::map<int, std::vector<Eigen::Index>> by_chart;
  for (Eigen::Index t = 0; t < r.uv.rows(); ++t)
    if (kept[t] && r.chart[t] >= 0) by_chart[r.chart[t]].push_back(t);
  for (const auto& [chart, triangles] : by_chart) {
    std::map<std::pair<double, double>, int> vertex_of_uv;
    std::vector<std::array<int, 3>> faces;
    for (Eigen::Index t : triangles) {
      const auto q = r.uv.row(t);
      std::array<int, 3> face{};
      for (int k = 0; k < 3; ++k)
        face[k] = vertex_of_uv.emplace(std::make_pair(q[2 * k], q[2 * k + 1]), static_cast<int>(vertex_of_uv.size()))
                      .first->second;
      faces.push_back(face);
    }
    std::map<std::pair<int, int>, std::vector<int>> edge_faces;
    for (size_t f = 0; f < faces.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f][k], b = faces[f][(k + 1) % 3];
        edge_faces[{std::min(a, b), std::max(a, b)}].push_back(static_cast<int>(f));
      }
    std::vector<int> piece(faces.size());
    for (size_t f = 0; f < faces.size(); ++f) piece[f] = static_cast<int>(f);
    std::function<int(int)> root = [&](int f) { return piece[f] == f ? f : piece[f] = root(piece[f]); };
    for (const auto& [edge, incident] : edge_faces) {
      ASSERT_LE(incident.size(), 2u) << "chart " << chart << ": an edge with more than two triangles";
      if (incident.size() == 2) piece[root(incident[0])] = root(incident[1]);
    }
    std::map<int, std::set<int>> vertices;
    std::map<int, int> face_count, edge_count;
    std::map<int, std::vector<std::pair<int, int>>> boundary;
    for (size_t f = 0; f < faces.size(); ++f) {
      ++face_count[root(static_cast<int>(f))];
      for (int v : faces[f]) vertices[root(static_cast<int>(f))].insert(v);
    }
    for (const auto& [edge, incident] : edge_faces) {
      ++edge_count[root(incident[0])];
      if (incident.size() == 1) boundary[root(incident[0])].push_back(edge);
    }
    for (const auto& [p, count] : face_count) {
      const int chi = static_cast<int>(vertices[p].size()) - edge_count[p] + count;
      std::map<int, int> degree, link;
      std::function<int(int)> find = [&](int v) {
        return link.emplace(v, v).first->second == v ? v : link[v] = find(link[v]);
      };
      for (const auto& [a, b] : boundary[p]) {
        ++degree[a];
        ++degree[b];
        link[find(a)] = find(b);
      }
      std::set<int> loop_roots;
      for (const auto& [a, b] : boundary[p]) loop_roots.insert(find(a));
      int loops = static_cast<int>(loop_roots.size());
      for (const auto& [v, d] : degree) loops += d / 2 - 1;
      EXPECT_GE(loops, 1) << "chart " << chart;
      EXPECT_EQ(chi, 2 - loops) << "chart " << chart << " (a piece of " << count << " triangles) is not genus 0";
    }
    if (!holes_kept) {
      EXPECT_EQ(face_count.size(), 1u) << "chart " << chart << " falls apart";
      const auto only = face_count.begin()->first;
      EXPECT_EQ(static_cast<int>(vertices[only].size()) - edge_count[only] + face_count[only], 1)
          << "chart " << chart << " is not a disk";
    }
  }
}

// Unwrap on every shared mesh: charts are verified disks, the UV triangles keep the input orientation (so the corner
// order maps back correctly), no flip, no overlap.
class UnwrapShared : public ::testing::TestWithParam<std::string> {};

TEST_P(UnwrapShared, EveryChartIsABijectiveDisk) {
  MeshBuildOptions build;
  build.weld = GetParam().find(".stl") != std::string::npos;
  const auto a = analyse_file(GetParam(), build);
  for (int run = 0; run < 4; ++run) {
    // the three methods with the mesh's holes kept inside the charts (the default), then automatic with them linked
    const UnwrapMethod method = run == 1   ? UnwrapMethod::tutte
                                : run == 2 ? UnwrapMethod::mean_value
                                           : UnwrapMethod::automatic;
    UnwrapOptions options;
    options.method = method;
    options.fill_holes = run < 3;
    const UnwrapResult r = unwrap(a.mesh, a.triangles.faces, options, nullptr, &a.triangles.tri_polygon);
    SCOPED_TRACE(GetParam() + " " + to_string(method) + (options.fill_holes ? "" : ", holes linked"));
    ASSERT_FALSE(r.charts.empty());
    for (const ChartReport& c : r.charts) {
      EXPECT_TRUE(c.disk) << "chart " << c.index << ": " << c.note;
      EXPECT_EQ(c.metrics.flipped, 0) << "chart " << c.index;
      EXPECT_EQ(c.metrics.overlaps, 0) << "chart " << c.index;
    }
    EXPECT_EQ(r.metrics.flipped, 0);
    EXPECT_TRUE(r.uv.allFinite());
    EXPECT_GE(r.uv.minCoeff(), 0.0);
    EXPECT_LE(r.uv.maxCoeff(), 1.0 + 1e-9);
    // per input triangle kept by the repair: UV orientation agrees with the repaired orientation
    std::vector<char> flipped(static_cast<size_t>(a.triangles.faces.rows()), 0), kept(flipped.size(), 0);
    for (int f = 0; f < a.mesh.face_count(); ++f) {
      kept[a.mesh.surface.face_origin[f]] = 1;
      flipped[a.mesh.surface.face_origin[f]] = a.mesh.surface.face_flipped[f];
    }
    int wrong = 0;
    for (Eigen::Index t = 0; t < r.uv.rows(); ++t) {
      if (!kept[t]) continue;
      EXPECT_GE(r.chart[t], 0);
      const auto q = r.uv.row(t);
      const double area = (q[2] - q[0]) * (q[5] - q[1]) - (q[3] - q[1]) * (q[4] - q[0]);
      wrong += flipped[t] ? area > 0 : area < 0;
    }
    EXPECT_EQ(wrong, 0);
    expect_uv_charts_genus_zero(r, kept, options.fill_holes);
    // a seam is a pair of input vertices; the charts' boundaries are exactly seams + the surface's own boundary
    for (const auto& s : r.seams) EXPECT_LT(s[0], s[1]);
  }
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, UnwrapShared,
                         ::testing::Values("moebius.obj", "bob_small.ply", "eight.off", "couplingdown.off",
                                           "elephant-with-holes.off", "spot.obj", "3holes.off", "holes.off",
                                           "fertility.off", "knot2.off", "rocker-arm.obj", "camelhead.off",
                                           "double-torus-3-holes.off", "suzanne.obj", "messy/blobby-shuffled.off",
                                           "messy/pig.stl", "messy/polygon_mesh.off", "messy/teapot.obj"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

// A torus grid with user seams: one meridian and one longitude give one disk and need no added seam; the meridian
// alone leaves a cylinder, which gets one added cut.
void torus(int n, int k, RowMatrixX3d& V, RowMatrixX3i& F) {
  V.resize(n * k, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const double a = 2 * M_PI * i / n, b = 2 * M_PI * j / k;
      V.row(i * k + j) << (2 + std::cos(b)) * std::cos(a), (2 + std::cos(b)) * std::sin(a), std::sin(b);
    }
  F.resize(2 * n * k, 3);
  int f = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < k; ++j) {
      const int a = i * k + j, b = ((i + 1) % n) * k + j, c = ((i + 1) % n) * k + (j + 1) % k, d = i * k + (j + 1) % k;
      F.row(f++) << a, b, c;
      F.row(f++) << a, c, d;
    }
}

TEST(Unwrap, UserSeamsDefineChartsAndHandleCutsAreAddedOnlyWhereNeeded) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  torus(40, 20, V, F);
  const Mesh mesh = build_mesh(V, F);
  std::vector<std::array<int, 2>> meridian, both;
  for (int j = 0; j < 20; ++j) meridian.push_back({j, (j + 1) % 20});  // ring i = 0
  both = meridian;
  for (int i = 0; i < 40; ++i) both.push_back({i * 20, ((i + 1) % 40) * 20});  // j = 0 around the big circle
  UnwrapOptions options;
  const UnwrapResult two = unwrap(mesh, F, options, &both);
  ASSERT_EQ(two.charts.size(), 1u);
  EXPECT_TRUE(two.charts[0].disk);
  EXPECT_TRUE(two.added_seams.empty());
  EXPECT_EQ(two.seams.size(), both.size());
  EXPECT_EQ(two.metrics.flipped, 0);
  EXPECT_LT(two.metrics.symmetric_dirichlet, 4.5);  // a torus cut into a square is close to developable
  const UnwrapResult one = unwrap(mesh, F, options, &meridian);
  ASSERT_EQ(one.charts.size(), 1u);
  EXPECT_TRUE(one.charts[0].disk);
  EXPECT_FALSE(one.added_seams.empty());
  EXPECT_EQ(one.metrics.flipped, 0);
  std::vector<std::array<int, 2>> bad = {{0, 2 * 20 + 7}};
  EXPECT_THROW(unwrap(mesh, F, options, &bad), std::invalid_argument);
}

TEST(Unwrap, CamelheadDefaultAndConformalThresholds) {
  const auto a = analyse_file("camelhead.off");
  UnwrapOptions options;
  const UnwrapResult automatic = unwrap(a.mesh, a.triangles.faces, options);
  EXPECT_EQ(automatic.metrics.flipped, 0);
  EXPECT_EQ(automatic.metrics.overlaps, 0);
  EXPECT_LE(automatic.metrics.symmetric_dirichlet, 60.0);
  EXPECT_LE(automatic.metrics.quasi_conformal_mean, 1.15);
  // the benchmark's Blender ABF with the same seams: 4.271 (QC 1.025); ours, measured 4.178 (QC 1.024)
  EXPECT_LE(automatic.metrics.symmetric_dirichlet, 4.25);
  EXPECT_LE(automatic.metrics.quasi_conformal_mean, 1.05);
  EXPECT_EQ(automatic.metrics.charts, 1);
  ASSERT_EQ(automatic.charts.size(), 1u);
  EXPECT_GT(automatic.charts[0].cones, 0);
  EXPECT_FALSE(automatic.cone_seams.empty());
  const std::set<std::array<int, 2>> used(automatic.seams.begin(), automatic.seams.end());
  for (const auto& e : automatic.cone_seams) EXPECT_TRUE(used.count(e));
  options.cones.max_cones = 0;  // without cones no map of this head is both near-conformal and near-isometric
  const UnwrapResult uncut = unwrap(a.mesh, a.triangles.faces, options);
  EXPECT_TRUE(uncut.cone_seams.empty());
  EXPECT_GT(uncut.metrics.quasi_conformal_mean, 1.15);
  options.cones = ConeOptions{};
  options.method = UnwrapMethod::conformal;
  const UnwrapResult conformal = unwrap(a.mesh, a.triangles.faces, options);
  EXPECT_EQ(conformal.metrics.flipped, 0);
  EXPECT_LE(conformal.metrics.quasi_conformal_mean, 1.15);
}

TEST(DistortionCones, AFlatDiskNeedsNone) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  grid(12, 12, V, F);
  const SurfaceGraph g = build_surface_graph(V, F);
  const DistortionCones dc = distortion_cones(V, F, g, boundary_loops(g).at(0), ConeOptions{});
  EXPECT_TRUE(dc.cones.empty());
  EXPECT_TRUE(dc.seams.empty());
  EXPECT_NEAR(dc.scale_before, 1.0, 1e-9);  // no curvature: u = 0
  ConeOptions bad;
  bad.max_cones = -1;
  EXPECT_THROW(distortion_cones(V, F, g, boundary_loops(g).at(0), bad), std::invalid_argument);
  bad = ConeOptions{};
  bad.max_scale = 0.5;
  EXPECT_THROW(distortion_cones(V, F, g, boundary_loops(g).at(0), bad), std::invalid_argument);
}

// Seam edges (disk vertex pairs) that form a forest in which every tree holds a vertex of the loop, with every cone
// on it: cutting such seams leaves a disk.
void expect_trees_on_the_boundary(const Disk& d, const DistortionCones& dc) {
  std::vector<int> parent(static_cast<size_t>(d.graph.vertex_count));
  for (size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  std::function<int(int)> root = [&](int v) { return parent[v] == v ? v : parent[v] = root(parent[v]); };
  for (size_t i = 1; i < d.loop.size(); ++i) parent[root(d.loop[i])] = root(d.loop[0]);
  for (const auto& [a, b] : dc.seams) {
    ASSERT_GE(find_edge(d.graph, a, b), 0);
    EXPECT_NE(root(a), root(b)) << "the seams close a cycle at " << a << "-" << b;
    parent[root(a)] = root(b);
  }
  for (int c : dc.cones) EXPECT_EQ(root(c), root(d.loop[0])) << "cone " << c << " is not joined to the boundary";
}

TEST(DistortionCones, CamelheadConesJoinTheBoundaryAndRemoveTheAreaDistortion) {
  const Disk d = camelhead();
  ConeOptions options;
  const DistortionCones dc = distortion_cones(d.V, d.F, d.graph, d.loop, options);
  ASSERT_FALSE(dc.cones.empty());
  EXPECT_LE(static_cast<int>(dc.cones.size()), options.max_cones);
  EXPECT_GT(dc.scale_before, options.max_scale);
  EXPECT_LT(dc.scale_after, dc.scale_before);
  if (dc.note.empty()) EXPECT_LE(dc.scale_after, options.max_scale);
  expect_trees_on_the_boundary(d, dc);
  std::vector<char> seam(static_cast<size_t>(d.graph.edge_count()), 0);
  for (const auto& [a, b] : dc.seams) seam[find_edge(d.graph, a, b)] = 1;
  const CutMesh cut = cut_open(d.V, d.F, d.graph, seam);
  ASSERT_TRUE(cut.is_disk());
  // The conformal map keeping the boundary lengths, before and after: the cones take out the area distortion.
  const RowMatrixX2d before = boundary_first_flattening(d.V, d.F, d.graph, d.loop);
  const SurfaceGraph cg = build_surface_graph(cut.positions, cut.faces);
  const std::vector<int> cut_loop = boundary_loops(cg).at(0);
  const RowMatrixX2d after = boundary_first_flattening(cut.positions, cut.faces, cg, cut_loop);
  EXPECT_EQ(flips(cut.faces, after), 0);
  EXPECT_FALSE(boundary_self_intersects(after, cut_loop));
  const UVMetrics mb = uv_metrics(d.V, d.F, corner_uv(d.F, before), VectorXi::Zero(d.F.rows()));
  const UVMetrics ma =
      uv_metrics(cut.positions, cut.faces, corner_uv(cut.faces, after), VectorXi::Zero(cut.faces.rows()));
  EXPECT_GT(mb.symmetric_dirichlet, 100.0);
  EXPECT_LT(ma.symmetric_dirichlet, 10.0);
  EXPECT_LT(ma.quasi_conformal_mean, 1.1);
  // A looser scale limit needs no more cones; a budget of one gives the first greedy cone.
  options.max_scale = 16.0;
  EXPECT_LE(distortion_cones(d.V, d.F, d.graph, d.loop, options).cones.size(), dc.cones.size());
  options = ConeOptions{};
  options.max_cones = 1;
  const DistortionCones one = distortion_cones(d.V, d.F, d.graph, d.loop, options);
  ASSERT_EQ(one.cones.size(), 1u);
  EXPECT_EQ(one.cones[0], dc.cones[0]);
  EXPECT_FALSE(one.note.empty());  // the budget, not the limit, stopped it
  // place_cones alone: a smaller budget places a prefix; joining a prefix gives a forest on the boundary too
  options.max_cones = 12;
  const ConePlacement all = place_cones(d.V, d.F, d.graph, d.loop, options);
  options.max_cones = 2;
  const ConePlacement two = place_cones(d.V, d.F, d.graph, d.loop, options);
  ASSERT_GE(all.cones.size(), 2u);
  ASSERT_EQ(two.cones.size(), 2u);
  EXPECT_TRUE(std::equal(two.cones.begin(), two.cones.end(), all.cones.begin()));
  const ConeJoin joined = join_cones(d.graph, d.loop, two.cones);
  DistortionCones prefix;
  prefix.cones = joined.cones;
  prefix.seams = joined.seams;
  EXPECT_EQ(prefix.cones, two.cones);
  expect_trees_on_the_boundary(d, prefix);
  EXPECT_TRUE(join_cones(d.graph, d.loop, {}).seams.empty());
}

// Area-weighted variance of the log area scale of a map, measured from the triangles (3D area vs UV area, after
// the global rescale): what the area-balanced boundary scale lowers.
double log_scale_variance(const RowMatrixX3d& V, const RowMatrixX3i& F, const RowMatrixX2d& uv) {
  std::vector<double> area(static_cast<size_t>(F.rows())), scale(static_cast<size_t>(F.rows()));
  double total = 0.0, mean = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::Vector3d p0 = V.row(F(t, 0)), p1 = V.row(F(t, 1)), p2 = V.row(F(t, 2));
    area[t] = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    scale[t] = 0.5 * std::log(0.5 * signed_area(F, uv, t) / area[t]);  // log of the linear scale
    total += area[t];
    mean += area[t] * scale[t];
  }
  mean /= total;
  double variance = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) variance += area[t] * (scale[t] - mean) * (scale[t] - mean);
  return variance / total;
}

TEST(BoundaryFirstFlattening, AreaBalancedBoundaryLowersTheAreaDistortionOfTheConedRockerArm) {
  // rocker-arm cut into a disk and coned as the default unwrap does it
  const auto a = analyse_file("rocker-arm.obj");
  UnwrapOptions options;
  options.balance_steps = 0;
  const UnwrapResult plain = unwrap(a.mesh, a.triangles.faces, options);
  ASSERT_EQ(plain.charts.size(), 1u);
  ASSERT_GT(plain.charts[0].cones, 0);
  std::vector<char> seam;
  const SurfaceGraph g0 = build_surface_graph(a.mesh.positions, a.mesh.surface.faces);
  seam.assign(static_cast<size_t>(g0.edge_count()), 0);
  std::vector<int> local(static_cast<size_t>(a.mesh.input_vertex_count), -1);
  for (int v = 0; v < a.mesh.vertex_count(); ++v) local[a.mesh.surface.vertex_origin[v]] = v;
  for (const auto& [u, w] : plain.seams) seam[find_edge(g0, local[u], local[w])] = 1;
  const CutMesh cut = cut_open(a.mesh.positions, a.mesh.surface.faces, g0, seam);
  ASSERT_TRUE(cut.is_disk());
  const SurfaceGraph g = build_surface_graph(cut.positions, cut.faces);
  const std::vector<int> loop = boundary_loops(g).at(0);

  const BoundaryFirstFlattening bff(cut.positions, cut.faces, g, loop);
  EXPECT_TRUE(bff.area_balanced_scale(0).isZero(0.0));
  const RowMatrixX2d kept = bff.flatten();
  EXPECT_TRUE(kept.isApprox(boundary_first_flattening(cut.positions, cut.faces, g, loop), 1e-9));
  const Eigen::VectorXd scale = bff.area_balanced_scale(3);
  ASSERT_EQ(scale.size(), static_cast<Eigen::Index>(loop.size()));
  EXPECT_GT(scale.cwiseAbs().maxCoeff(), 1e-3);
  const RowMatrixX2d balanced = bff.flatten(scale);
  EXPECT_EQ(flips(cut.faces, balanced), 0);
  EXPECT_FALSE(boundary_self_intersects(balanced, loop));
  // kept lengths: boundary edges as in 3D (up to the closing); balanced: scaled by e^u
  const double v_kept = log_scale_variance(cut.positions, cut.faces, kept);
  const double v_balanced = log_scale_variance(cut.positions, cut.faces, balanced);
  EXPECT_LT(v_balanced, 0.7 * v_kept) << v_kept << " -> " << v_balanced;
  const VectorXi one = VectorXi::Zero(cut.faces.rows());
  const UVMetrics mk = uv_metrics(cut.positions, cut.faces, corner_uv(cut.faces, kept), one);
  const UVMetrics mb = uv_metrics(cut.positions, cut.faces, corner_uv(cut.faces, balanced), one);
  EXPECT_LT(mb.symmetric_dirichlet, mk.symmetric_dirichlet - 0.1);
  EXPECT_LT(mb.quasi_conformal_mean, 1.06);  // still conformal
  // more steps do not undo it
  EXPECT_LT(log_scale_variance(cut.positions, cut.faces, bff.flatten(bff.area_balanced_scale(10))), 0.7 * v_kept);
  EXPECT_THROW(bff.flatten(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(ShortestPaths, GrowingSourcesEqualOneSearchFromThemAll) {
  const Disk d = camelhead();
  std::vector<double> weights = d.graph.edge_length;
  for (int e = 0; e < d.graph.edge_count(); e += 7) weights[e] = kBlocked;  // some blocked edges too
  GrowingShortestPaths growing(d.graph, weights);
  std::vector<int> all;
  const std::vector<std::vector<int>> batches = {
      {d.loop[0], d.loop[d.loop.size() / 2]}, {100, 2000}, {d.loop[0]}, {5000}};
  for (const std::vector<int>& batch : batches) {
    growing.add_sources(batch);
    all.insert(all.end(), batch.begin(), batch.end());
    const ShortestPaths once = shortest_paths(d.graph, all, weights);
    const ShortestPaths& grown = growing.paths();
    int reached = 0;
    for (int v = 0; v < d.graph.vertex_count; ++v) {
      ASSERT_EQ(std::isfinite(grown.distance[v]), std::isfinite(once.distance[v])) << v;
      if (!std::isfinite(once.distance[v])) continue;
      ++reached;
      EXPECT_NEAR(grown.distance[v], once.distance[v], 1e-12 * (1.0 + once.distance[v])) << v;
      // the predecessor chain is a shortest path ending at a source
      const std::vector<int> path = grown.path_to_source(v);
      EXPECT_NE(std::find(all.begin(), all.end(), path.back()), all.end());
      EXPECT_NEAR(grown.distance[path.back()], 0.0, 0.0);
    }
    EXPECT_GT(reached, d.graph.vertex_count / 2);
  }
  EXPECT_THROW(growing.add_sources({-1}), std::out_of_range);
}

TEST(ShortestPaths, GrowingWithTargetsIsExactForTheTargets) {
  // Sources added in rounds, each search allowed to stop once its targets are final: the targets' distances and
  // paths must equal one full search from all sources so far, every other distance must be an upper bound with a
  // real path, and the early stop must have left some vertex short of its distance (else it tests nothing).
  const Disk d = camelhead();
  const std::vector<double>& length = d.graph.edge_length;
  GrowingShortestPaths growing(d.graph);
  std::vector<int> all, targets = {100, 2000, 5000, 9000, d.loop[3]};
  const std::vector<std::vector<int>> batches = {{d.loop.begin(), d.loop.end()}, {1500, 1501}, {7000}};
  bool stopped_early = false;
  for (const std::vector<int>& batch : batches) {
    growing.add_sources(batch, targets);
    all.insert(all.end(), batch.begin(), batch.end());
    const ShortestPaths once = shortest_paths(d.graph, all);
    const ShortestPaths& grown = growing.paths();
    for (int t : targets) {
      EXPECT_NEAR(grown.distance[t], once.distance[t], 1e-12 * (1.0 + once.distance[t])) << t;
      const std::vector<int> path = grown.path_to_source(t);
      double along = 0.0;
      for (size_t i = 0; i + 1 < path.size(); ++i) along += length[find_edge(d.graph, path[i], path[i + 1])];
      EXPECT_NEAR(along, once.distance[t], 1e-9 * (1.0 + once.distance[t])) << t;
      EXPECT_NE(std::find(all.begin(), all.end(), path.back()), all.end());
    }
    for (int v = 0; v < d.graph.vertex_count; ++v) {
      ASSERT_GE(grown.distance[v], once.distance[v] - 1e-12 * (1.0 + once.distance[v])) << v;
      if (grown.distance[v] > once.distance[v] + 1e-9) stopped_early = true;
      if (!std::isfinite(grown.distance[v])) continue;
      double along = 0.0;
      const std::vector<int> path = grown.path_to_source(v);
      for (size_t i = 0; i + 1 < path.size(); ++i) along += length[find_edge(d.graph, path[i], path[i + 1])];
      EXPECT_NEAR(along, grown.distance[v], 1e-9 * (1.0 + along)) << v;
    }
  }
  EXPECT_TRUE(stopped_early);
  // Then a target nearer the new source than the earlier targets, then no targets at all: the search left off by
  // the early stops resumes, so these are exact too (the first for its target, the last everywhere).
  growing.add_sources({42}, {43});
  all.push_back(42);
  EXPECT_NEAR(growing.paths().distance[43], shortest_paths(d.graph, all).distance[43], 1e-12);
  growing.add_sources({4000});
  all.push_back(4000);
  const ShortestPaths once = shortest_paths(d.graph, all);
  for (int v = 0; v < d.graph.vertex_count; ++v)
    ASSERT_NEAR(growing.paths().distance[v], once.distance[v], 1e-12 * (1.0 + once.distance[v])) << v;
  EXPECT_THROW(growing.add_sources({5}, {-3}), std::out_of_range);
}

TEST(SparseSolver, SolvingIntoAKeptBufferGivesTheSameSolutions) {
  // the same system solved again and again into one buffer, then a larger one factored with the same solver: each
  // answer is the plain solve's, whatever the buffer held before
  auto path = [](int n) {
    Eigen::SparseMatrix<double> A(n, n);
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
      t.emplace_back(i, i, 3.0 + i % 2);
      if (i > 0) t.emplace_back(i, i - 1, -1.0), t.emplace_back(i - 1, i, -1.0);
    }
    A.setFromTriplets(t.begin(), t.end());
    return A;
  };
  SparseSolver solver;
  Eigen::MatrixXd x;
  for (int n : {5, 5, 40}) {
    const Eigen::SparseMatrix<double> A = path(n);
    solver.factor(A);
    for (int k = 0; k < 3; ++k) {
      const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 3);
      solver.solve(b, x);
      ASSERT_EQ(x.rows(), n);
      EXPECT_LT((x - solver.solve(b)).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_LT((A * x - b).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  // a factorization that failed leaves nothing to solve with: the solve says so instead of answering
  Eigen::SparseMatrix<double> indefinite = path(5);
  indefinite.coeffRef(2, 2) = -10.0;
  EXPECT_THROW(solver.factor(indefinite), std::runtime_error);
  EXPECT_THROW(solver.solve(Eigen::MatrixXd::Ones(5, 1), x), std::runtime_error);
}

TEST(SparseSolver, GivenOrderSolvesTheSameSystem) {
  // The cone prediction's elimination order, restricted to the disk cut along its cone seams, orders that disk's
  // factorization: the same solution as CHOLMOD's own order, and BFF's map of the cut disk is the same.
  const Disk d = camelhead();
  const ConePlacement placed = place_cones(d.V, d.F, d.graph, d.loop, ConeOptions{});
  ASSERT_FALSE(placed.cones.empty());
  ASSERT_EQ(placed.elimination_rank.size(), static_cast<size_t>(d.graph.vertex_count));
  std::set<int> ranks;
  for (int v = 0; v < d.graph.vertex_count; ++v)
    if (placed.elimination_rank[v] >= 0) ranks.insert(placed.elimination_rank[v]);
  EXPECT_EQ(ranks.size() + d.loop.size(), static_cast<size_t>(d.graph.vertex_count));  // every interior vertex once
  const ConeJoin joined = join_cones(d.graph, d.loop, placed.cones);
  std::vector<char> seam(static_cast<size_t>(d.graph.edge_count()), 0);
  for (const auto& [a, b] : joined.seams) seam[find_edge(d.graph, a, b)] = 1;
  const CutMesh cut = cut_open(d.V, d.F, d.graph, seam, /*analyse=*/false);
  const SurfaceGraph cg = build_surface_graph(cut.positions, cut.faces);
  const std::vector<int> loop = boundary_loops(cg).at(0);
  std::vector<int> rank(static_cast<size_t>(cut.vertex_origin.size()));
  for (Eigen::Index v = 0; v < cut.vertex_origin.size(); ++v) rank[v] = placed.elimination_rank[cut.vertex_origin[v]];
  const RowMatrixX2d own = BoundaryFirstFlattening(cut.positions, cut.faces, cg, loop).flatten();
  const RowMatrixX2d given = BoundaryFirstFlattening(cut.positions, cut.faces, cg, loop, 0.0, rank).flatten();
  ASSERT_EQ(own.rows(), given.rows());
  EXPECT_LT((own - given).cwiseAbs().maxCoeff(), 1e-9 * own.cwiseAbs().maxCoeff());

  // SparseSolver directly: a given order, the order it reports, and refusals.
  Eigen::SparseMatrix<double> A(4, 4);
  std::vector<Eigen::Triplet<double>> t = {{0, 0, 4},  {1, 1, 5},  {2, 2, 6},  {3, 3, 7},  {1, 0, -1},
                                           {0, 1, -1}, {3, 2, -2}, {2, 3, -2}, {3, 0, -1}, {0, 3, -1}};
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(4, 2);
  SparseSolver plain, ordered;
  plain.factor(A);
  ordered.factor(A, {1, 3, 0, 2});
  EXPECT_LT((plain.solve(b) - ordered.solve(b)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((A * ordered.solve(b) - b).cwiseAbs().maxCoeff(), 1e-12);
  std::vector<int> reported = ordered.ordering();
  if (SparseSolver::backend() == "cholmod") {
    // the order given is the order used: 1, 3, 0, 2 is already a postorder of its elimination tree (1 and 3 are
    // children of 0, 0 of 2), so CHOLMOD's postordering keeps it; its own order for A is another (2, 3, 1, 0)
    EXPECT_EQ(reported, (std::vector<int>{1, 3, 0, 2}));
    plain.factor(A);
    const std::vector<int> own = plain.ordering();
    EXPECT_NE(own, reported);  // its own order differs, so the test tells them apart
  }
  std::sort(reported.begin(), reported.end());
  if (!reported.empty()) EXPECT_EQ(reported, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_THROW(ordered.factor(A, {0, 1, 2}), std::invalid_argument);
  EXPECT_THROW(ordered.factor(A, {0, 1, 1, 2}), std::invalid_argument);
  EXPECT_THROW(ordered.factor(A, {0, 1, 2, 4}), std::invalid_argument);
  // a matrix without rows (CHOLMOD would crash on it) or not square is refused by every entry point
  const Eigen::SparseMatrix<double> empty(0, 0), wide(2, 3);
  for (const Eigen::SparseMatrix<double>* m : {&empty, &wide}) {
    SparseSolver s;
    EXPECT_THROW(s.factor(*m), std::invalid_argument);
    EXPECT_THROW(s.analyze_pattern(*m), std::invalid_argument);
    EXPECT_THROW(s.refactor(*m), std::invalid_argument);
  }
  EXPECT_THROW(SparseSolver().factor(empty, {}), std::invalid_argument);
}

TEST(ConePlacer, LendsItsFactorizationToTheDiskCutAlongTheConeSeams) {
  // BFF of the cut disk solving with the cone prediction's factorization (its interior block restricted in place)
  // gives the map of BFF's own factorization; afterwards the placer predicts as a fresh one does.
  const Disk d = camelhead();
  ConeOptions options;
  ConePlacer placer(d.V, d.F, d.graph, d.loop);
  const std::vector<int> cones = placer.extend({}, options.max_cones, options.max_scale);
  ASSERT_GE(cones.size(), 2u);
  const ConeJoin joined = join_cones(d.graph, d.loop, cones);
  std::vector<char> seam(static_cast<size_t>(d.graph.edge_count()), 0);
  for (const auto& [a, b] : joined.seams) seam[find_edge(d.graph, a, b)] = 1;
  const CutMesh cut = cut_open(d.V, d.F, d.graph, seam, /*analyse=*/false);
  const SurfaceGraph cg = build_surface_graph(cut.positions, cut.faces);
  const std::vector<int> loop = boundary_loops(cg).at(0);
  const Eigen::Index n = cut.vertex_origin.size();
  std::vector<char> inside(static_cast<size_t>(n), 1), kept(static_cast<size_t>(d.V.rows()), 0);
  for (int v : loop) inside[v] = 0;
  for (Eigen::Index v = 0; v < n; ++v)
    if (inside[v]) kept[cut.vertex_origin[v]] = 1;
  LentFactor lent = placer.lend_factor(kept);
  ASSERT_NE(lent.solver, nullptr);
  std::vector<int> row(static_cast<size_t>(n), -1);
  for (Eigen::Index v = 0; v < n; ++v)
    if (inside[v]) row[v] = lent.row[cut.vertex_origin[v]];
  lent.row = row;
  const BoundaryFirstFlattening own(cut.positions, cut.faces, cg, loop);
  const BoundaryFirstFlattening borrowed(cut.positions, cut.faces, cg, loop, 0.0, {}, &lent);
  const Eigen::VectorXd g_own = own.area_balanced_scale(3), g_borrowed = borrowed.area_balanced_scale(3);
  EXPECT_LT((g_own - g_borrowed).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + g_own.cwiseAbs().maxCoeff()));
  const RowMatrixX2d a = own.flatten(g_own), b = borrowed.flatten(g_own);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff());
  // a lent factor that misses an interior vertex is ignored (BFF factors its own): the same map
  LentFactor partial = lent;
  partial.row[std::find(inside.begin(), inside.end(), 1) - inside.begin()] = -1;
  const RowMatrixX2d c = BoundaryFirstFlattening(cut.positions, cut.faces, cg, loop, 0.0, {}, &partial).flatten();
  EXPECT_LT((own.flatten() - c).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff());
  // The placer after lending: a prediction that needs new Green's functions (the first cone excluded) restores the
  // full block, so it matches a fresh placer's.
  std::vector<char> excluded(static_cast<size_t>(d.V.rows()), 0);
  excluded[cones[0]] = 1;
  ConePlacer fresh(d.V, d.F, d.graph, d.loop);
  const std::vector<int> other = placer.extend({}, options.max_cones, options.max_scale, excluded);
  EXPECT_EQ(other, fresh.extend({}, options.max_cones, options.max_scale, excluded));
  EXPECT_NEAR(placer.scale(other), fresh.scale(other), 1e-9 * fresh.scale(other));
  EXPECT_EQ(placer.lend_factor({}).solver, nullptr);  // one flag per disk vertex, or nothing is lent
}

TEST(DistortionCones, SeamsNeverUseBlockedEdges) {
  const Disk d = camelhead();
  const DistortionCones free = distortion_cones(d.V, d.F, d.graph, d.loop, ConeOptions{});
  ASSERT_FALSE(free.seams.empty());
  // Block every edge of the first path and all edges around the first cone: the cone moves, the seams go round.
  std::vector<char> blocked(static_cast<size_t>(d.graph.edge_count()), 0);
  for (const auto& [a, b] : free.seams) blocked[find_edge(d.graph, a, b)] = 1;
  const int first = free.cones[0];
  for (int j = d.graph.vertex_edge_start[first]; j < d.graph.vertex_edge_start[first + 1]; ++j)
    blocked[d.graph.vertex_edges[j]] = 1;
  const DistortionCones dc = distortion_cones(d.V, d.F, d.graph, d.loop, ConeOptions{}, blocked);
  ASSERT_FALSE(dc.cones.empty());
  for (int c : dc.cones) EXPECT_NE(c, first);
  for (const auto& [a, b] : dc.seams) EXPECT_FALSE(blocked[find_edge(d.graph, a, b)]) << a << "-" << b;
  expect_trees_on_the_boundary(d, dc);
}

TEST(DistortionCones, PlacerResumesFromAnyConesAndSkipsExcludedVertices) {
  const Disk d = camelhead();
  ConeOptions options;
  const ConePlacement placed = place_cones(d.V, d.F, d.graph, d.loop, options);
  ASSERT_GE(placed.cones.size(), 3u);
  ConePlacer placer(d.V, d.F, d.graph, d.loop);
  EXPECT_EQ(placer.extend({}, options.max_cones, options.max_scale), placed.cones);
  // resumed after the first two: the rest of the same greedy sequence
  const std::vector<int> first(placed.cones.begin(), placed.cones.begin() + 2);
  const std::vector<int> rest = placer.extend(first, options.max_cones - 2, options.max_scale);
  EXPECT_TRUE(std::equal(rest.begin(), rest.end(), placed.cones.begin() + 2));
  EXPECT_EQ(rest.size(), placed.cones.size() - 2);
  // an excluded vertex is replaced by the next candidate; the prediction with it is not
  std::vector<char> excluded(static_cast<size_t>(d.V.rows()), 0);
  excluded[placed.cones[0]] = 1;
  const std::vector<int> other = placer.extend({}, options.max_cones, options.max_scale, excluded);
  ASSERT_FALSE(other.empty());
  EXPECT_EQ(std::count(other.begin(), other.end(), placed.cones[0]), 0);
  EXPECT_NEAR(placer.scale({}), placed.scale_before, 1e-9 * placed.scale_before);
  EXPECT_NEAR(placer.scale(placed.cones), placed.scale_after, 1e-9 * placed.scale_after);
  EXPECT_LT(placer.scale(first), placer.scale({}));
  EXPECT_THROW(placer.extend({d.loop[0]}, 1, 4.0), std::invalid_argument);  // a boundary vertex is no cone
}

TEST(Unwrap, ConesAreAddedOnTopOfUserSeamsUnlessMaxConesIsZero) {
  const auto a = analyse_file("camelhead.off");  // a disk: no seam is needed, the cones lower the distortion
  const std::vector<std::array<int, 2>> none;    // the user's seams: none
  UnwrapOptions options;
  const UnwrapResult coned = unwrap(a.mesh, a.triangles.faces, options, &none);
  ASSERT_EQ(coned.charts.size(), 1u);
  EXPECT_GT(coned.charts[0].cones, 0);
  EXPECT_FALSE(coned.cone_seams.empty());
  EXPECT_EQ(coned.seams, coned.cone_seams);
  EXPECT_EQ(coned.metrics.flipped, 0);
  EXPECT_EQ(coned.metrics.overlaps, 0);
  EXPECT_LE(coned.metrics.quasi_conformal_mean, 1.05);
  EXPECT_LE(coned.metrics.symmetric_dirichlet, 4.4);
  options.cones.max_cones = 0;
  const UnwrapResult only = unwrap(a.mesh, a.triangles.faces, options, &none);
  EXPECT_TRUE(only.seams.empty());
  EXPECT_TRUE(only.cone_seams.empty());
  EXPECT_EQ(only.charts[0].cones, 0);
  EXPECT_EQ(only.metrics.flipped, 0);
  EXPECT_GT(only.metrics.quasi_conformal_mean, 1.15);
  // the chart that stays far from isometric without cones says so, with its energy and the target
  const Finding* above = test::find_kind(only.findings.warnings, "above_target_energy");
  ASSERT_NE(above, nullptr);
  EXPECT_EQ(above->count, 1);
  EXPECT_NE(above->message.find("the target 4.4"), std::string::npos) << above->message;
  EXPECT_EQ(test::find_kind(coned.findings.warnings, "above_target_energy"), nullptr);
}

// An n x n grid of squares without the cells `hole` names (a 2 x 2 hole in the middle of a 6 x 6 grid by default),
// the hole closed by a cone as unwrap keeps it; vertex (x, y) is (n + 1) y + x. Faces before `real` are the grid's.
struct KeptHoleGrid {
  int n = 6;
  RowMatrixX3d V;
  RowMatrixX3i F;
  int real = 0;
  SurfaceGraph graph;
  int at(int x, int y) const { return (n + 1) * y + x; }
  explicit KeptHoleGrid(
      int cells = 6,
      std::function<bool(int, int)> hole = [](int x, int y) { return x >= 2 && x < 4 && y >= 2 && y < 4; })
      : n(cells) {
    V.resize((n + 1) * (n + 1), 3);
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x <= n; ++x) V.row(at(x, y)) << x, y, 0.0;
    std::vector<std::array<int, 3>> faces;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (hole(x, y)) continue;
        faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
        faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
      }
    RowMatrixX3i grid(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t f = 0; f < faces.size(); ++f)
      grid.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
    real = static_cast<int>(grid.rows());
    std::vector<std::vector<int>> loops = boundary_loops(build_surface_graph(V, grid));
    std::sort(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
    const FilledSurface filled = cap_holes(V, grid, {loops[0]});  // the hole's rim, not the outer boundary
    V = filled.positions;
    F = filled.faces;
    graph = build_surface_graph(V, F);
  }
  std::vector<char> seams(const std::vector<std::array<int, 2>>& cells) const {
    std::vector<char> seam(static_cast<size_t>(graph.edge_count()), 0);
    for (const auto& [a, b] : cells) seam[find_edge(graph, a, b)] = 1;
    return seam;
  }
  // UV islands once the cone is gone: grid faces joined across edges that are not seams
  int islands(const std::vector<char>& seam) const {
    std::vector<int> id(static_cast<size_t>(real));
    std::iota(id.begin(), id.end(), 0);
    std::function<int(int)> root = [&](int f) { return id[f] == f ? f : id[f] = root(id[f]); };
    for (int e = 0; e < graph.edge_count(); ++e) {
      const int f = graph.edge_faces[e][0], g = graph.edge_faces[e][1];
      if (f >= 0 && g >= 0 && f < real && g < real && !seam[e]) id[root(f)] = root(g);
    }
    int count = 0;
    for (int f = 0; f < real; ++f) count += root(f) == f;
    return count;
  }
  bool one_disk(const std::vector<char>& seam) const {
    const CutMesh cut = cut_open(V, F, graph, seam, false);
    return graph_components(build_surface_graph(cut.positions, cut.faces)).one_disk();
  }
};

TEST(KeptHoleSeams, ASeamThatLeavesAHolesRimAndComesBackRunsAlongTheRimInstead) {
  const KeptHoleGrid g;
  // from the outer boundary to the rim at (2, 2), round the square below the hole, back to the rim at (3, 2)
  std::vector<char> seam = g.seams({{g.at(0, 2), g.at(1, 2)},
                                    {g.at(1, 2), g.at(2, 2)},
                                    {g.at(2, 2), g.at(2, 1)},
                                    {g.at(2, 1), g.at(3, 1)},
                                    {g.at(3, 1), g.at(3, 2)}});
  ASSERT_TRUE(g.one_disk(seam));
  ASSERT_EQ(g.islands(seam), 2);  // the square below the hole is held on by the cone only
  std::vector<char> added = seam;
  EXPECT_EQ(uv_internal::reroute_seams_along_kept_holes(g.F, g.graph, g.real, seam, added), 1);
  EXPECT_EQ(seam, g.seams({{g.at(0, 2), g.at(1, 2)}, {g.at(1, 2), g.at(2, 2)}, {g.at(2, 2), g.at(3, 2)}}));
  EXPECT_EQ(added, seam);
  EXPECT_TRUE(g.one_disk(seam));
  EXPECT_EQ(g.islands(seam), 1);
}

TEST(KeptHoleSeams, APieceThatOtherSeamsMeetMovesOnlyPastTheLastOfThem) {
  const KeptHoleGrid g;
  // the same path round the square below the hole, entered from below at (2, 1) and leaving the rim at (2, 2)
  std::vector<char> seam =
      g.seams({{g.at(2, 0), g.at(2, 1)}, {g.at(2, 1), g.at(2, 2)}, {g.at(2, 1), g.at(3, 1)}, {g.at(3, 1), g.at(3, 2)}});
  ASSERT_TRUE(g.one_disk(seam));
  ASSERT_EQ(g.islands(seam), 2);
  std::vector<char> added = seam;
  EXPECT_EQ(uv_internal::reroute_seams_along_kept_holes(g.F, g.graph, g.real, seam, added), 1);
  EXPECT_TRUE(g.one_disk(seam));
  EXPECT_EQ(g.islands(seam), 1);
  EXPECT_EQ(seam, g.seams({{g.at(2, 0), g.at(2, 1)}, {g.at(2, 1), g.at(2, 2)}, {g.at(2, 2), g.at(3, 2)}}));
}

TEST(KeptHoleSeams, AnIslandThatIsNotHeldByOneRimArcIsLeftAlone) {
  const KeptHoleGrid g;
  // a path between two points of the outer boundary cuts the corner square off: a chart of its own, not a piece
  // held on by a cone, so nothing moves
  std::vector<char> seam = g.seams({{g.at(0, 5), g.at(1, 5)}, {g.at(1, 5), g.at(1, 6)}});
  std::vector<char> before = seam, added = seam;
  EXPECT_EQ(uv_internal::reroute_seams_along_kept_holes(g.F, g.graph, g.real, seam, added), 0);
  EXPECT_EQ(seam, before);
}

TEST(KeptHoleSeams, TwoChordsAcrossTheGapOfAHoleSwapForItsRimEdges) {
  // a ring of hole cells round a 3 x 3 block, open at one cell on the right: the gap cell's left and right sides
  // are chords between rim vertices, its top and bottom the rim
  const KeptHoleGrid g(9, [](int x, int y) {
    const bool ring = x >= 2 && x <= 6 && y >= 2 && y <= 6 && (x == 2 || x == 6 || y == 2 || y == 6);
    return ring && !(x == 6 && y == 4);
  });
  const int apex = static_cast<int>(g.V.rows()) - 1;
  // from the outer boundary to the gap's right chord and into the cone, then out of it through the left chord into
  // the block: the gap cell is held on by the cone only
  std::vector<char> seam = g.seams({{g.at(9, 5), g.at(8, 5)},
                                    {g.at(8, 5), g.at(7, 5)},
                                    {g.at(7, 5), g.at(7, 4)},
                                    {g.at(7, 4), apex},
                                    {apex, g.at(6, 5)},
                                    {g.at(6, 5), g.at(6, 4)},
                                    {g.at(6, 4), g.at(5, 4)}});
  ASSERT_TRUE(g.one_disk(seam));
  ASSERT_EQ(g.islands(seam), 3);  // the outside, the gap cell and the block
  std::vector<char> added = seam;
  EXPECT_EQ(uv_internal::reroute_seams_along_kept_holes(g.F, g.graph, g.real, seam, added), 1);
  EXPECT_TRUE(g.one_disk(seam));
  EXPECT_EQ(g.islands(seam), 1);
  EXPECT_EQ(seam, g.seams({{g.at(9, 5), g.at(8, 5)},
                           {g.at(8, 5), g.at(7, 5)},
                           {g.at(7, 5), g.at(6, 5)},
                           {g.at(7, 4), g.at(6, 4)},
                           {g.at(7, 4), apex},
                           {apex, g.at(6, 5)},
                           {g.at(6, 4), g.at(5, 4)}}));
}

}  // namespace
}  // namespace genusmap
