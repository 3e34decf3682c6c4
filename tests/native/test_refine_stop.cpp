// Why the symmetric Dirichlet refinement stops: every reason has one name in RefineStop's table, and runs on a
// generated disk stop for the reason their options call for, with the map and counts that reason implies.
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/uv/boundary_map.h"
#include "genusmap/uv/fixed_boundary_map.h"
#include "genusmap/uv/symmetric_dirichlet.h"
#include "genusmap/uv/uv_overlaps.h"

namespace genusmap {

// gtest prints a stop reason by its name.
void PrintTo(RefineStop stop, std::ostream* out) { *out << to_string(stop); }

namespace {

struct BumpDisk {
  RowMatrixX3d V;
  RowMatrixX3i F;
  SurfaceGraph graph;
  std::vector<int> loop;
  RowMatrixX2d start;  // Tutte's map onto a circle: bijective, and distorted by the bump
};

// A size x size grid of the unit square lifted onto the bump z = h sin(pi x) sin(pi y).
BumpDisk bump_disk(int size, double h) {
  BumpDisk d;
  d.V.resize((size + 1) * (size + 1), 3);
  for (int j = 0; j <= size; ++j)
    for (int i = 0; i <= size; ++i) {
      const double x = double(i) / size, y = double(j) / size;
      d.V.row(j * (size + 1) + i) << x, y, h * std::sin(M_PI * x) * std::sin(M_PI * y);
    }
  d.F.resize(2 * size * size, 3);
  int f = 0;
  for (int j = 0; j < size; ++j)
    for (int i = 0; i < size; ++i) {
      const int a = j * (size + 1) + i, b = a + 1, c = a + size + 2, e = a + size + 1;
      d.F.row(f++) << a, b, c;
      d.F.row(f++) << a, c, e;
    }
  d.graph = build_surface_graph(d.V, d.F);
  d.loop = boundary_loops(d.graph).at(0);
  const RowMatrixX2d circle = map_boundary(d.V, d.loop, BoundaryShape::circle, BoundarySpacing::arc_length);
  d.start = fixed_boundary_map(d.V, d.F, d.graph, d.loop, circle, InteriorWeights::uniform);
  return d;
}

int flips(const RowMatrixX3i& F, const RowMatrixX2d& uv) {
  int n = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::RowVector2d a = uv.row(F(t, 0)), b = uv.row(F(t, 1)), c = uv.row(F(t, 2));
    n += !((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0);
  }
  return n;
}

TEST(RefineStop, EveryReasonHasOneNameThatReadsBack) {
  const std::vector<std::string> names = enum_names<RefineStop>();
  EXPECT_EQ(names.size(), 6u);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const std::string& name : names) EXPECT_EQ(to_string(from_string<RefineStop>(name)), name);
  // The texts a user reads: unwrap's note says "refinement stopped: the proxy solve failed".
  EXPECT_EQ(to_string(RefineStop::proxy_solve_failed), "the proxy solve failed");
  EXPECT_EQ(to_string(RefineStop::target_reached), "target reached");
  EXPECT_EQ(to_string(RefineStop::max_iterations), "max_iterations");
  try {
    from_string<RefineStop>("gave up");
    FAIL() << "an unknown stop reason was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("got 'gave up'"), std::string::npos) << message;
    for (const std::string& name : names) EXPECT_NE(message.find("'" + name + "'"), std::string::npos) << message;
  }
}

TEST(RefineStop, EachRunStopsForTheReasonItsOptionsCallFor) {
  const BumpDisk d = bump_disk(12, 0.4);
  ASSERT_EQ(flips(d.F, d.start), 0);

  RefineOptions options;
  options.target_energy = 0.0;
  const RefineResult converged = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, d.start, options);
  EXPECT_TRUE(converged.stop == RefineStop::converged || converged.stop == RefineStop::stalled_against_barrier)
      << to_string(converged.stop);
  EXPECT_LT(converged.iterations, options.max_iterations);
  EXPECT_LT(converged.energy, converged.initial_energy);
  EXPECT_GT(converged.initial_energy, 4.0);  // the bump distorts Tutte's map
  EXPECT_EQ(flips(d.F, converged.uv), 0);
  EXPECT_FALSE(boundary_self_intersects(converged.uv, d.loop));

  options.max_iterations = 1;
  const RefineResult capped = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, d.start, options);
  EXPECT_EQ(capped.stop, RefineStop::max_iterations);
  EXPECT_EQ(capped.iterations, 1);
  EXPECT_LT(capped.energy, capped.initial_energy);
  EXPECT_GT(capped.energy, converged.energy);

  options.max_iterations = 30;
  options.target_energy = 0.5 * (converged.initial_energy + converged.energy);
  const RefineResult early = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, d.start, options);
  EXPECT_EQ(early.stop, RefineStop::target_reached);
  EXPECT_GE(early.iterations, 1);
  EXPECT_LE(early.energy, options.target_energy);
  EXPECT_GT(early.energy, converged.energy);

  options.target_energy = 2.0 * converged.initial_energy;  // already within it: the start comes back, scaled
  const RefineResult start = refine_symmetric_dirichlet(d.V, d.F, d.graph, d.loop, d.start, options);
  EXPECT_EQ(start.stop, RefineStop::target_reached);
  EXPECT_EQ(start.iterations, 0);
  EXPECT_EQ(start.energy, start.initial_energy);
  const double scale = start.uv.norm() / d.start.norm();
  EXPECT_NEAR((start.uv - scale * d.start).cwiseAbs().maxCoeff(), 0.0, 1e-12 * start.uv.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace genusmap
