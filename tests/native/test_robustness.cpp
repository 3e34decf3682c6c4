// Results that must never be silently wrong: finite UVs beside charts that are not mapped, small closed meshes cut
// into disks, the same results at any scale, degenerate components named and left out, metrics that read a collapsed
// map as infinitely distorted, and a solver that reports failures without printing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "genusmap/cut/cut_handles.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/tree_cotree.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/topology/analyze_topology.h"
#include "genusmap/topology/graph_components.h"
#include "genusmap/uv/pack_charts.h"
#include "genusmap/uv/unwrap.h"
#include "genusmap/uv/uv_metrics.h"
#include "test_support.h"

namespace genusmap {
namespace {

struct Soup {
  RowMatrixX3d V;
  RowMatrixX3i F;
};

Soup read(const std::string& name) {
  const auto a = test::analyse_file(name);
  return {a.soup.positions, a.triangles.faces};
}

Soup tetrahedron() {
  Soup s{RowMatrixX3d(4, 3), RowMatrixX3i(4, 3)};
  s.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  s.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return s;
}

// Two apexes over an n-gon: 2n faces, closed, genus 0.
Soup bipyramid(int n) {
  Soup s{RowMatrixX3d(n + 2, 3), RowMatrixX3i(2 * n, 3)};
  s.V.row(0) << 0, 0, 1;
  s.V.row(1) << 0, 0, -1;
  for (int i = 0; i < n; ++i) s.V.row(2 + i) << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0.0;
  for (int i = 0; i < n; ++i) {
    const int a = 2 + i, b = 2 + (i + 1) % n;
    s.F.row(2 * i) << 0, a, b;
    s.F.row(2 * i + 1) << 1, b, a;
  }
  return s;
}

// An n x m grid on a torus of revolution: closed, genus 1.
Soup torus(int n, int m) {
  Soup s{RowMatrixX3d(n * m, 3), RowMatrixX3i(2 * n * m, 3)};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      s.V.row(i * m + j) << (2 + 0.7 * std::cos(v)) * std::cos(u), (2 + 0.7 * std::cos(v)) * std::sin(u),
          0.7 * std::sin(v);
      const int a = i * m + j, b = ((i + 1) % n) * m + j, c = ((i + 1) % n) * m + (j + 1) % m, d = i * m + (j + 1) % m;
      s.F.row(2 * (i * m + j)) << a, b, c;
      s.F.row(2 * (i * m + j) + 1) << a, c, d;
    }
  return s;
}

Soup combine(const std::vector<Soup>& parts) {
  Soup out;
  Eigen::Index n = 0, m = 0;
  for (const Soup& p : parts) n += p.V.rows(), m += p.F.rows();
  out.V.resize(n, 3);
  out.F.resize(m, 3);
  n = m = 0;
  for (const Soup& p : parts) {
    out.V.middleRows(n, p.V.rows()) = p.V;
    out.F.middleRows(m, p.F.rows()) = p.F.array() + static_cast<int>(n);
    n += p.V.rows(), m += p.F.rows();
  }
  return out;
}

UnwrapResult unwrap_soup(const Soup& s, const UnwrapOptions& options = {}) {
  MeshBuildOptions build;
  build.halfedge = false;
  return unwrap(build_mesh(s.V, s.F, build), s.F, options);
}

std::set<std::array<int, 2>> seam_set(const std::vector<std::array<int, 2>>& seams) {
  std::set<std::array<int, 2>> out;
  for (auto [a, b] : seams) out.insert({std::min(a, b), std::max(a, b)});
  return out;
}

TEST(RobustnessPack, AChartNumberWithoutVerticesTakesNoPlaceAndLeavesTheOthersFinite) {
  // charts 0 and 2 hold a triangle each; chart 1 (unmapped) has no vertex
  RowMatrixX2d uv(6, 2);
  uv << 0, 0, 1, 0, 0, 1, 5, 5, 7, 5, 5, 6;
  RowMatrixX3i F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  VectorXi chart(6);
  chart << 0, 0, 0, 2, 2, 2;
  const double efficiency = pack_charts(uv, F, chart, 0.01);
  ASSERT_TRUE(uv.allFinite());
  EXPECT_GT(efficiency, 0.0);
  EXPECT_GE(uv.minCoeff(), 0.0);
  EXPECT_LE(uv.maxCoeff(), 1.0);
}

TEST(RobustnessUnwrap, ChartsBesideOneThatIsNotMappedGetFiniteUVs) {
  const Soup eight = read("eight.off");
  Soup shifted = eight;
  shifted.V.col(0).array() += 3.0;
  Soup collinear{RowMatrixX3d(3, 3), RowMatrixX3i(1, 3)};
  collinear.V << 5, 0, 0, 6, 0, 0, 7, 0, 0;
  collinear.F << 0, 1, 2;
  for (const Soup& middle : {tetrahedron(), collinear}) {
    const Soup s = combine({eight, middle, shifted});
    for (UnwrapMethod method : {UnwrapMethod::automatic, UnwrapMethod::tutte}) {
      UnwrapOptions options;
      options.method = method;
      options.iterations = 3;
      const UnwrapResult r = unwrap_soup(s, options);
      ASSERT_TRUE(r.uv.allFinite());
      EXPECT_EQ(r.metrics.flipped, 0);
      for (Eigen::Index t = 0; t < s.F.rows(); ++t) {
        const bool in_middle = t >= eight.F.rows() && t < eight.F.rows() + middle.F.rows();
        if (!in_middle || middle.F.rows() == 4)
          EXPECT_GE(r.chart[t], 0) << t;  // the tetrahedron is mapped too
        else
          EXPECT_EQ(r.chart[t], -1);
      }
    }
  }
}

TEST(RobustnessCut, ClosedGenus0MeshesOpenIntoOneDisk) {
  std::vector<Soup> meshes{tetrahedron()};
  for (int n = 3; n <= 20; ++n) meshes.push_back(bipyramid(n));
  for (const Soup& s : meshes) {
    MeshBuildOptions build;
    build.halfedge = false;
    const Mesh mesh = build_mesh(s.V, s.F, build);
    for (bool tree_cotree : {false, true}) {
      CutOptions options;
      options.force_tree_cotree = tree_cotree;
      const CutResult cut = cut_handles(mesh, options);
      ASSERT_EQ(cut.components.size(), 1u);
      EXPECT_TRUE(cut.components[0].disk) << s.F.rows() << " faces: " << cut.components[0].reason;
      EXPECT_GE(cut.seams.size(), 2u);
    }
    const UnwrapResult r = unwrap_soup(s);
    ASSERT_EQ(r.charts.size(), 1u) << s.F.rows() << " faces";
    EXPECT_TRUE(r.charts[0].disk);
    EXPECT_EQ(r.metrics.flipped, 0);
    EXPECT_TRUE(r.uv.allFinite());
    EXPECT_EQ((r.chart.array() >= 0).count(), s.F.rows());
  }
}

TEST(RobustnessCut, TreeCotreeCutsAClosedSphereAlongTwoEdges) {
  const Soup s = bipyramid(6);
  const SurfaceGraph g = build_surface_graph(s.V, s.F);
  const std::vector<char> seam = tree_cotree_cut(g, std::vector<char>(static_cast<size_t>(g.edge_count()), 0));
  EXPECT_EQ(std::count(seam.begin(), seam.end(), 1), 2);
  const CutMesh cut = cut_open(s.V, s.F, g, seam, /*analyse=*/false);
  EXPECT_TRUE(graph_components(build_surface_graph(cut.positions, cut.faces)).one_disk());
}

TEST(RobustnessUnwrap, CoarseToriAreUnwrappedIntoOneDisk) {
  for (auto [n, m] : std::vector<std::array<int, 2>>{{3, 3}, {3, 4}, {4, 4}, {5, 7}}) {
    const Soup s = torus(n, m);
    const UnwrapResult r = unwrap_soup(s);
    ASSERT_EQ(r.charts.size(), 1u) << n << "x" << m;
    EXPECT_TRUE(r.charts[0].disk) << n << "x" << m;
    EXPECT_EQ(r.metrics.flipped, 0) << n << "x" << m;
    EXPECT_TRUE(r.uv.allFinite());
    EXPECT_EQ((r.chart.array() >= 0).count(), s.F.rows());
  }
}

TEST(RobustnessScale, TheMeshIsNormalisedSoEveryScaleGivesTheSameResults) {
  const Soup eight = read("eight.off");
  MeshBuildOptions build;
  build.halfedge = false;
  const Mesh base = build_mesh(eight.V, eight.F, build);
  const UnwrapResult unit = unwrap(base, eight.F, {});
  const CutResult unit_cut = cut_handles(base);
  // powers of ten round the input (3 * x and 1e80 * x are not exact), powers of two do not
  const double power_of_two = std::ldexp(1.0, 260);
  for (double scale : {1e-300, 1e-100, 3.0, 1e80, power_of_two, 1e200}) {
    const RowMatrixX3d V = eight.V * scale;
    const Mesh mesh = build_mesh(V, eight.F, build);
    EXPECT_NEAR(mesh.frame.scale() / scale, base.frame.scale(), 1e-12 * base.frame.scale());
    EXPECT_LT((mesh.positions - base.positions).cwiseAbs().maxCoeff(), 1e-14);  // the same normalised mesh
    EXPECT_EQ(test::find_kind(mesh.findings.warnings, "zero_area_face"), nullptr) << scale;
    const TopologyReport topology = analyze_topology(mesh);
    EXPECT_EQ(topology.components[0].genus, 2);
    const CutResult cut = cut_handles(mesh);
    EXPECT_EQ(seam_set(cut.seams), seam_set(unit_cut.seams));
    EXPECT_NEAR(cut.seam_length / scale, unit_cut.seam_length, 1e-9 * unit_cut.seam_length);  // input units
    const UnwrapResult r = unwrap(mesh, eight.F, {});
    EXPECT_EQ(r.metrics.flipped, 0);
    EXPECT_EQ(seam_set(r.seams), seam_set(unit.seams));
    EXPECT_NEAR(r.metrics.symmetric_dirichlet, unit.metrics.symmetric_dirichlet,
                1e-9 * unit.metrics.symmetric_dirichlet);
    EXPECT_NEAR(r.seam_length, unit.seam_length, 1e-9 * unit.seam_length);
    if (scale == power_of_two)  // the area in input units (at 1e200 or 1e-300 it is beyond float64: inf or 0)
      EXPECT_NEAR(r.metrics.area / (scale * scale), unit.metrics.area, 1e-9 * unit.metrics.area);
    EXPECT_TRUE(r.uv.allFinite());
  }
}

TEST(RobustnessScale, InputWithNoSurfaceIsRefused) {
  Soup s = tetrahedron();
  s.V.setConstant(3.0);
  try {
    build_mesh(s.V, s.F);
    FAIL() << "coincident vertices were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no extent"), std::string::npos) << e.what();
  }
  s.V << 0, 0, 0, 1, 1, 0, 2, 2, 0, 3, 3, 0;
  try {
    build_mesh(s.V, s.F);
    FAIL() << "collinear vertices were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("all 4 face(s) have zero area"), std::string::npos) << e.what();
  }
}

TEST(RobustnessUnwrap, ADegenerateComponentIsNamedAndLeftOutAndTheRestUnwrapped) {
  const Soup eight = read("eight.off");
  Soup collinear{RowMatrixX3d(3, 3), RowMatrixX3i(1, 3)};
  collinear.V << 5, 0, 0, 6, 0, 0, 7, 0, 0;
  collinear.F << 0, 1, 2;
  const Soup s = combine({eight, collinear});
  const UnwrapResult r = unwrap_soup(s);
  const Eigen::Index bad = eight.F.rows();
  EXPECT_EQ(r.chart[bad], -1);
  EXPECT_EQ((r.chart.head(bad).array() >= 0).count(), bad);
  EXPECT_EQ(r.metrics.flipped, 0);
  const Finding* w = test::find_kind(r.findings.warnings, "chart_zero_area");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->example, bad);
  EXPECT_NE(w->message.find("component 1 (input face(s) " + std::to_string(bad) + ")"), std::string::npos)
      << w->message;
  MeshBuildOptions build;
  build.halfedge = false;
  const CutResult cut = cut_handles(build_mesh(s.V, s.F, build));
  ASSERT_EQ(cut.components.size(), 2u);
  EXPECT_EQ(cut.components[1].method, CutMethod::skipped);
  EXPECT_NE(cut.components[1].reason.find("zero area"), std::string::npos);
  EXPECT_TRUE(cut.components[0].disk);
}

TEST(RobustnessUvMetrics, ScaledUVsMeasureLikeTheOriginalsAndCollapsedOnesAreInfinitelyDistorted) {
  const Soup eight = read("eight.off");
  const UnwrapResult r = unwrap_soup(eight);
  const VectorXi chart = VectorXi::Zero(eight.F.rows());
  // one chart: the corner UVs as returned (per input triangle, the input's own corner order)
  int count = 0;
  const VectorXi charts = uv_charts(eight.F, r.uv, count);
  const UVMetrics base = uv_metrics(eight.V, eight.F, r.uv, charts, false);
  EXPECT_EQ(base.flipped, 0);
  EXPECT_EQ(base.degenerate, 0);
  for (double scale : {1e-300, 1e-150, 1e150, 1e300}) {
    const CornerUV scaled = r.uv * scale;
    const UVMetrics m = uv_metrics(eight.V, eight.F, scaled, charts, false);
    EXPECT_EQ(m.flipped, 0) << scale;
    EXPECT_NEAR(m.symmetric_dirichlet, base.symmetric_dirichlet, 1e-9 * base.symmetric_dirichlet) << scale;
    EXPECT_NEAR(m.quasi_conformal_max, base.quasi_conformal_max, 1e-9 * base.quasi_conformal_max) << scale;
  }
  const UVMetrics zero = uv_metrics(eight.V, eight.F, CornerUV::Zero(eight.F.rows(), 6), chart, false);
  EXPECT_EQ(zero.degenerate, eight.F.rows());
  EXPECT_EQ(zero.flipped, eight.F.rows());
  EXPECT_EQ(zero.symmetric_dirichlet, std::numeric_limits<double>::infinity());
  EXPECT_EQ(zero.quasi_conformal_mean, std::numeric_limits<double>::infinity());
  CornerUV one = r.uv;
  one.row(7) << one(7, 0), one(7, 1), one(7, 0), one(7, 1), one(7, 0), one(7, 1);
  const UVMetrics collapsed = uv_metrics(eight.V, eight.F, one, charts, false);
  EXPECT_EQ(collapsed.degenerate, 1);
  EXPECT_GE(collapsed.flipped, 1);
  EXPECT_EQ(collapsed.symmetric_dirichlet, std::numeric_limits<double>::infinity());
}

TEST(RobustnessSolver, AFailedFactorizationThrowsAndPrintsNothing) {
  Eigen::SparseMatrix<double> A(3, 3);
  A.insert(0, 0) = 1.0;
  A.insert(1, 1) = -1.0;  // indefinite
  A.insert(2, 2) = 1.0;
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  SparseSolver solver;
  EXPECT_THROW(solver.factor(A), std::runtime_error);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(RobustnessSolver, ABlockFactoredInASharedEliminationRankSolvesIt) {
  RowMatrixX3d V;
  RowMatrixX3i F;
  test::icosahedron_sphere(3, V, F);
  Eigen::SparseMatrix<double> L = cotan_laplacian(V, F);
  Eigen::SparseMatrix<double> I(L.rows(), L.cols());
  I.setIdentity();
  L += 1e-3 * I;
  const std::vector<int> rank = elimination_rank(L);
  ASSERT_EQ(rank.size(), static_cast<size_t>(V.rows()));
  EXPECT_EQ(std::set<int>(rank.begin(), rank.end()).size(), rank.size());  // a permutation
  // the block on every vertex but the first ten, in the shared rank's order
  std::vector<int> kept;
  for (int v = 10; v < V.rows(); ++v) kept.push_back(v);
  const std::vector<int> order = ranked_order(rank, kept);
  ASSERT_EQ(order.size(), kept.size());
  for (size_t j = 1; j < order.size(); ++j) EXPECT_LT(rank[kept[order[j - 1]]], rank[kept[order[j]]]);
  const Eigen::Index n = static_cast<Eigen::Index>(kept.size());
  const Eigen::SparseMatrix<double> A = L.bottomRightCorner(n, n);
  SparseSolver solver;
  solver.factor(A, order);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 2);
  EXPECT_LT((A * solver.solve(b) - b).norm(), 1e-9 * b.norm());
  // the same order through the block's own vertex list: its part of the rank, unknowns numbered 0..n-1
  std::vector<int> own(kept.size());
  std::iota(own.begin(), own.end(), 0);
  EXPECT_EQ(ranked_order(part_rank(rank, kept), own), order);
  EXPECT_TRUE(part_rank({}, kept).empty());
  // without a rank for every unknown, or with ranks shared, no order: the solver orders itself, and solves
  EXPECT_TRUE(ranked_order({}, kept).empty());
  SparseSolver itself;
  itself.factor(A, {});
  EXPECT_LT((A * itself.solve(b) - b).norm(), 1e-9 * b.norm());
  std::vector<int> tied = rank;
  tied[kept[1]] = tied[kept[0]];
  EXPECT_TRUE(ranked_order(tied, kept).empty());
}

}  // namespace
}  // namespace genusmap
