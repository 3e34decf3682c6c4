// The Reeb graph of Lee et al.'s harmonic field has exactly g loops on every closed shared mesh, and a loop count
// in [g, 2g + k - 1] on the bordered ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "genusmap/cut/cut_open.h"
#include "genusmap/field/extremum_constraints.h"
#include "genusmap/field/harmonic_field.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/mesh/component_submesh.h"
#include "genusmap/reeb/reeb_graph.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

struct Case {
  const char* file;
};

class ReebLoops : public ::testing::TestWithParam<const char*> {};

TEST_P(ReebLoops, LoopCountMatchesGenus) {
  const Analysed a = analyse_file(GetParam());
  for (const ComponentTopology& c : a.topology.components) {
    const Submesh s = component_submesh(a.mesh, c.index);
    const SurfaceGraph g = build_surface_graph(s.positions, s.faces);
    const auto seeds = farthest_pair(g);
    const Eigen::VectorXd f = harmonic_field(s.positions, s.faces, g, {seeds[0], seeds[1]}, {0.0, 1.0});
    // harmonic: L f = 0 at every free vertex, with L assembled independently (triplets, both triangles)
    const Eigen::VectorXd residual = cotan_laplacian(s.positions, s.faces) * f;
    double worst = 0.0, scale = 0.0;
    for (int v = 0; v < g.vertex_count; ++v) {
      scale = std::max(scale, std::abs(residual[v]));
      if (v != seeds[0] && v != seeds[1]) worst = std::max(worst, std::abs(residual[v]));
    }
    EXPECT_LT(worst, 1e-9 * scale);
    EXPECT_NEAR(f.minCoeff(), 0.0, 1e-9);
    EXPECT_NEAR(f.maxCoeff(), 1.0, 1e-9);
    const ReebGraph r = reeb_graph(g, f);
    const int loops = r.loop_count();
    if (c.closed) {
      EXPECT_EQ(loops, c.genus) << "component " << c.index << ", " << r.critical_vertices.size() << " critical";
    } else {
      EXPECT_GE(loops, c.genus);
      EXPECT_LE(loops, 2 * c.genus + c.boundary_loops() - 1);
    }
    EXPECT_EQ(static_cast<int>(r.cycle_basis().size()), loops);

    // Para-Graph's field: the minimum at the source and equal maxima at the protrusion tips; still g loops
    const ExtremumConstraints ex = protrusion_extrema(g, seeds[0]);
    ASSERT_FALSE(ex.maxima.empty());
    std::vector<int> constrained{ex.minimum};
    constrained.insert(constrained.end(), ex.maxima.begin(), ex.maxima.end());
    std::vector<double> values(constrained.size(), 1.0);
    values[0] = 0.0;
    const Eigen::VectorXd fp = harmonic_field(s.positions, s.faces, constrained, values);
    for (int tip : ex.maxima) EXPECT_NEAR(fp[tip], 1.0, 1e-12);
    const ReebGraph rp = reeb_graph(g, fp);
    if (c.closed) EXPECT_EQ(rp.loop_count(), c.genus);
    // every vertex belongs to a node of its own band, and arcs join consecutive bands
    for (const ReebArc& arc : r.arcs) {
      EXPECT_EQ(r.node_band[arc.lower], arc.level);
      EXPECT_EQ(r.node_band[arc.upper], arc.level + 1);
      EXPECT_FALSE(arc.contour_edges.empty());
    }
  }
}

// The Dirichlet blocks written straight into compressed columns are the blocks of the cotangent Laplacian assembled
// from triplets; exact weights have the disk's angle sums (Gauss-Bonnet).
TEST(DirichletLaplacian, BlocksOfTheCotanLaplacianOnCamelhead) {
  const Analysed a = analyse_file("camelhead.off");
  const Submesh s = component_submesh(a.mesh, 0);
  const SurfaceGraph g = build_surface_graph(s.positions, s.faces);
  const std::vector<std::vector<int>> loops = boundary_loops(g);
  ASSERT_EQ(loops.size(), 1u);
  std::vector<int> fixed = loops[0];
  int inner = 0;
  while (std::find(fixed.begin(), fixed.end(), inner) != fixed.end()) ++inner;
  fixed.push_back(inner);
  fixed.insert(fixed.begin(), inner);  // listed twice: the last position counts
  const std::vector<double> w = cotan_edge_weights(s.positions, s.faces, g);
  const DirichletLaplacian d = dirichlet_laplacian(g, w, fixed);
  const int n = g.vertex_count, nf = d.free_count();
  ASSERT_EQ(nf, n - static_cast<int>(loops[0].size()) - 1);
  EXPECT_EQ(d.fixed_position[inner], static_cast<int>(fixed.size()) - 1);
  EXPECT_TRUE(std::is_sorted(d.free_vertex.begin(), d.free_vertex.end()));
  for (int i = 0; i < nf; ++i) EXPECT_EQ(d.index[d.free_vertex[i]], i);
  for (int v : fixed) EXPECT_EQ(d.index[v], -1);
  // lower triangle only, then compare with the selections of L
  for (int j = 0; j < d.Aff.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d.Aff, j); it; ++it) ASSERT_GE(it.row(), j);
  const Eigen::SparseMatrix<double> L = cotan_laplacian(s.positions, s.faces);
  Eigen::SparseMatrix<double> Pf(n, nf), Px(n, static_cast<Eigen::Index>(fixed.size()));
  std::vector<Eigen::Triplet<double>> pf, px;
  for (int i = 0; i < nf; ++i) pf.emplace_back(d.free_vertex[i], i, 1.0);
  for (int v = 0; v < n; ++v)
    if (d.fixed_position[v] >= 0) px.emplace_back(v, d.fixed_position[v], 1.0);
  Pf.setFromTriplets(pf.begin(), pf.end());
  Px.setFromTriplets(px.begin(), px.end());
  const Eigen::SparseMatrix<double> Lff = Pf.transpose() * L * Pf, Lfx = Pf.transpose() * L * Px;
  const Eigen::SparseMatrix<double> Aff = d.Aff.selfadjointView<Eigen::Lower>();
  EXPECT_LT((Aff - Lff).norm(), 1e-12 * L.norm());
  EXPECT_LT((d.Afx - Lfx).norm(), 1e-12 * L.norm());
  EXPECT_GT(d.Afx.nonZeros(), 0);
  EXPECT_THROW(dirichlet_laplacian(g, w, {n}), std::invalid_argument);
  EXPECT_THROW(dirichlet_laplacian(g, w, {-1}), std::invalid_argument);
  EXPECT_THROW(dirichlet_laplacian(g, std::vector<double>(3, 1.0), fixed), std::invalid_argument);

  // exact weights: negative somewhere (camelhead has obtuse angles), the clamped ones never are; angle sums obey
  // Gauss-Bonnet for a disk: sum over interior (2 pi - angles) + sum over the boundary (pi - angles) = 2 pi
  CotanOptions exact;
  exact.exact = true;
  Eigen::VectorXd angles;
  const std::vector<double> we = cotan_edge_weights(s.positions, s.faces, g, exact, &angles);
  EXPECT_LT(*std::min_element(we.begin(), we.end()), 0.0);
  EXPECT_GT(*std::min_element(w.begin(), w.end()), 0.0);
  std::vector<char> on_loop(static_cast<size_t>(n), 0);
  for (int v : loops[0]) on_loop[v] = 1;
  double total = 0.0;
  for (int v = 0; v < n; ++v) total += (on_loop[v] ? M_PI : 2.0 * M_PI) - angles[v];
  EXPECT_NEAR(total, 2.0 * M_PI, 1e-8);
  for (int e = 0; e < g.edge_count(); ++e)
    if (we[e] > w[e] * (1.0 + 1e-12)) ADD_FAILURE() << "a clamped weight below the exact one at edge " << e;
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, ReebLoops,
                         ::testing::Values("bob_small.ply", "eight.off", "couplingdown.off", "3holes.off",
                                           "fertility.off", "knot2.off", "rocker-arm.obj", "spot.obj",
                                           "elephant-with-holes.off", "holes.off", "camelhead.off",
                                           "double-torus-3-holes.off"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           std::string name = info.param;
                           for (char& ch : name)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace genusmap::test
