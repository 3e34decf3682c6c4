// The Reeb graph of Lee et al.'s harmonic field has exactly g loops on every closed shared mesh, and a loop count
// in [g, 2g + k - 1] on the bordered ones.
#include <gtest/gtest.h>

#include "genusmap/field/extremum_constraints.h"
#include "genusmap/field/harmonic_field.h"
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
    const Eigen::VectorXd f = harmonic_field(s.positions, s.faces, {seeds[0], seeds[1]}, {0.0, 1.0});
    // the edge-graph assembly gives the same field as the matrix one
    const Eigen::VectorXd f_graph = harmonic_field(s.positions, s.faces, g, {seeds[0], seeds[1]}, {0.0, 1.0});
    EXPECT_LT((f - f_graph).cwiseAbs().maxCoeff(), 1e-8);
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
