// handle_loops on generated surfaces of genus 1 to over 100 (plates with a grid of through holes, closed and with one
// border, a coarse genus-3 plate, a lattice of bars): exactly g loops, each a simple cycle of mesh edges, classed
// handle or tunnel, drawn from a Reeb cycle (or a cotree edge where a Reeb cycle gave none), no two sharing an edge,
// and the surface cut along all of them is one connected genus-0 surface (each loop cuts exactly one handle).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/topology/graph_components.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

std::set<Cell> refined(const std::set<Cell>& cells, int factor) {
  std::set<Cell> out;
  for (const Cell& c : cells)
    for (int i = 0; i < factor; ++i)
      for (int j = 0; j < factor; ++j)
        for (int k = 0; k < factor; ++k) out.insert({factor * c[0] + i, factor * c[1] + j, factor * c[2] + k});
  return out;
}

// A plate `thickness` cubes thick with a columns x rows grid of through holes one cube wide and one cube apart.
std::set<Cell> hole_grid(int columns, int rows, int thickness = 1) {
  std::set<Cell> cells;
  for (int x = 0; x < 2 * columns + 1; ++x)
    for (int y = 0; y < 2 * rows + 1; ++y)
      if (x % 2 == 0 || y % 2 == 0)
        for (int z = 0; z < thickness; ++z) cells.insert({x, y, z});
  return cells;
}

// The bars along the edges of an n x n x n grid of cubes: genus 3n(n+1)^2 - (n+1)^3 + 1.
std::set<Cell> lattice(int n) {
  std::set<Cell> cells;
  for (int x = 0; x <= 2 * n; ++x)
    for (int y = 0; y <= 2 * n; ++y)
      for (int z = 0; z <= 2 * n; ++z)
        if ((x % 2 == 0) + (y % 2 == 0) + (z % 2 == 0) >= 2) cells.insert({x, y, z});
  return cells;
}

struct Generated {
  const char* name;
  std::set<Cell> cells;
  int open;
  int genus;
};

std::vector<Generated> generated() {
  return {
      {"genus3_plate", hole_grid(3, 1), 0, 3},         {"genus3_plate_x2", refined(hole_grid(3, 1), 2), 0, 3},
      {"grid_10x10", hole_grid(10, 10), 0, 100},       {"grid_6x6_x2", refined(hole_grid(6, 6), 2), 0, 36},
      {"open_grid_10x10", hole_grid(10, 10), 1, 100},  {"open_grid_6x5_x2", refined(hole_grid(6, 5), 2), 2, 30},
      {"lattice_2_x2", refined(lattice(2), 2), 0, 28},
  };
}

// The surface cut along the loops (graph edges marked in `seam`): components, genus and boundary loops.
std::tuple<int, int, int> cut_topology(const RowMatrixX3d& V, const RowMatrixX3i& F, const SurfaceGraph& g,
                                       const std::vector<char>& seam) {
  const CutMesh cut = cut_open(V, F, g, seam);
  const GraphComponents c = graph_components(build_surface_graph(cut.positions, cut.faces));
  if (c.components.size() != 1) return {static_cast<int>(c.components.size()), -1, -1};
  const int chi = c.components[0].euler_characteristic, b = c.components[0].boundary_loops;
  return {1, (2 - chi - b) / 2, b};
}

class HandleLoopsGenerated : public ::testing::TestWithParam<std::tuple<int, LoopStyle>> {};

TEST_P(HandleLoopsGenerated, OneNonSeparatingLoopPerHandle) {
  const auto [which, style] = GetParam();
  const Generated shape = generated()[which];
  const auto [V, F] = voxel_surface(shape.cells, shape.open);
  const SurfaceGraph g = build_surface_graph(V, F);
  const int holes = static_cast<int>(boundary_loops(g).size());
  ASSERT_EQ(holes, shape.open > 0 ? 1 : 0);
  ASSERT_EQ(2 - euler_characteristic(g) - holes, 2 * shape.genus) << "the generator's genus";
  HandleLoopOptions options;
  options.style = style;
  const HandleLoops found = handle_loops(V, F, g, options);
  EXPECT_EQ(found.genus, shape.genus);
  EXPECT_EQ(found.boundary_loops, holes);
  ASSERT_EQ(static_cast<int>(found.loops.size()), shape.genus) << "Reeb graph loops: " << found.reeb_loops;
  std::vector<char> seam(static_cast<size_t>(g.edge_count()), 0);
  for (const HandleLoop& loop : found.loops) {
    ASSERT_GE(loop.vertices.size(), 3u);
    EXPECT_NE(loop.kind, LoopKind::unknown);
    EXPECT_EQ(loop.reeb_cycle >= 0, loop.source != LoopSource::cotree);
    EXPECT_EQ(std::set<int>(loop.vertices.begin(), loop.vertices.end()).size(), loop.vertices.size()) << "not simple";
    for (int e : cycle_edges(g, loop.vertices)) {  // throws if a step is not an edge
      EXPECT_FALSE(g.is_boundary(e));
      EXPECT_FALSE(seam[e]) << "two loops share edge " << e;
      seam[e] = 1;
    }
  }
  const auto [components, genus, boundaries] = cut_topology(V, F, g, seam);
  EXPECT_EQ(components, 1);
  EXPECT_EQ(genus, 0);
  EXPECT_GE(boundaries, holes + 1);
}

INSTANTIATE_TEST_SUITE_P(Shapes, HandleLoopsGenerated,
                         ::testing::Combine(::testing::Range(0, static_cast<int>(generated().size())),
                                            ::testing::Values(LoopStyle::lee, LoopStyle::paragraph)),
                         [](const auto& info) {
                           return std::string(generated()[std::get<0>(info.param)].name) + "_" +
                                  to_string(std::get<1>(info.param));
                         });

TEST(HandleLoops, KindsOnATorusPlate) {
  // a ring of 8 cubes around one hole: Lee's walk goes around the hole (a tunnel loop: it spans a disk outside the
  // solid), the meridian around the ring's bar (a handle loop: a disk inside)
  const auto [V, F] = voxel_surface(refined(hole_grid(1, 1), 3));
  HandleLoopOptions lee, meridian;
  meridian.style = LoopStyle::paragraph;
  lee.smoothing = meridian.smoothing = false;
  const HandleLoops a = handle_loops(V, F, lee), b = handle_loops(V, F, meridian);
  ASSERT_EQ(a.loops.size(), 1u);
  ASSERT_EQ(b.loops.size(), 1u);
  EXPECT_EQ(a.loops[0].source, LoopSource::lee_walk);
  EXPECT_EQ(a.loops[0].kind, LoopKind::tunnel);
  EXPECT_EQ(b.loops[0].source, LoopSource::meridian);
  EXPECT_EQ(b.loops[0].kind, LoopKind::handle);
  EXPECT_EQ(classify_loop(V, F, a.loops[0].vertices), LoopKind::tunnel);
}

// An n x n quad grid on a torus (major radius 2, minor 0.5), two triangles a quad, outward.
std::pair<RowMatrixX3d, RowMatrixX3i> grid_torus(int n) {
  RowMatrixX3d V(n * n, 3);
  RowMatrixX3i F(2 * n * n, 3);
  auto index = [n](int i, int j) { return (i % n) * n + (j % n); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2.0 * M_PI * i / n, v = 2.0 * M_PI * j / n;
      V.row(index(i, j)) << (2.0 + 0.5 * std::cos(v)) * std::cos(u), (2.0 + 0.5 * std::cos(v)) * std::sin(u),
          0.5 * std::sin(v);
      F.row(2 * index(i, j)) << index(i, j), index(i + 1, j), index(i + 1, j + 1);
      F.row(2 * index(i, j) + 1) << index(i, j), index(i + 1, j + 1), index(i, j + 1);
    }
  return {V, F};
}

TEST(HandleLoops, ManyLoopsOnOneSurfaceAreClassedAsOneLoopIs) {
  constexpr int n = 24;
  const auto [V, F] = grid_torus(n);
  // loop k around the tube (a disk inside the solid) or around the hole (a disk across the hole)
  auto loop = [](int k, bool around_tube) {
    std::vector<int> vertices;
    for (int t = 0; t < n; ++t) vertices.push_back(around_tube ? k * n + t : t * n + k);
    return vertices;
  };
  LoopClassifier kind(V, F);
  // twice round: more loops than the classifier tells by the winding number before it builds its tree
  for (int round = 0; round < 2; ++round)
    for (int k = 0; k < n; ++k) {
      EXPECT_EQ(kind(loop(k, true)), LoopKind::handle) << k;
      EXPECT_EQ(kind(loop(k, false)), LoopKind::tunnel) << k;
      EXPECT_EQ(classify_loop(V, F, loop(k, true)), LoopKind::handle) << k;
      EXPECT_EQ(classify_loop(V, F, loop(k, false)), LoopKind::tunnel) << k;
    }
  // Turned inside out, the same kinds: the side of the surface, not its orientation, tells them.
  RowMatrixX3i inward = F;
  inward.col(1).swap(inward.col(2));
  LoopClassifier flipped(V, inward);
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(flipped(loop(k, true)), LoopKind::handle) << k;
    EXPECT_EQ(flipped(loop(k, false)), LoopKind::tunnel) << k;
  }
}

TEST(HandleLoops, BlockedEdgesAreNeverUsed) {
  const auto [V, F] = voxel_surface(refined(hole_grid(2, 1), 2));
  const SurfaceGraph g = build_surface_graph(V, F);
  // block every quad diagonal (edges whose ends differ in two coordinates)
  std::vector<char> blocked(static_cast<size_t>(g.edge_count()), 0);
  for (int e = 0; e < g.edge_count(); ++e) {
    const Eigen::RowVector3d d = V.row(g.edge_vertices[e][0]) - V.row(g.edge_vertices[e][1]);
    blocked[e] = (d.array() != 0.0).count() > 1;
  }
  const HandleLoops found = handle_loops(V, F, g, {}, blocked);
  ASSERT_EQ(found.loops.size(), 2u);
  for (const HandleLoop& loop : found.loops)
    for (int e : cycle_edges(g, loop.vertices)) EXPECT_FALSE(blocked[e]) << "loop on a blocked edge " << e;
}

TEST(HandleLoops, GenusZeroHasNoLoopsAndBadBlockedIsRefused) {
  const auto [V, F] = voxel_surface(refined({{0, 0, 0}}, 2));
  const HandleLoops none = handle_loops(V, F);
  EXPECT_EQ(none.genus, 0);
  EXPECT_TRUE(none.loops.empty());
  EXPECT_EQ(none.reeb_loops, -1);
  const SurfaceGraph g = build_surface_graph(V, F);
  try {
    handle_loops(V, F, g, {}, std::vector<char>(3, 0));
    FAIL() << "a blocked list of the wrong size was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what())
                  .find("blocked has 3 entries but the surface has " + std::to_string(g.edge_count()) + " edges"),
              std::string::npos)
        << error.what();
  }
}

TEST(ShortestPathsReuse, ClearedSearchEqualsAFreshOne) {
  // route_on_allowed_edges reuses one search for every detour of a walk: after clear() a search from a new source
  // must give exactly what a fresh search gives, at its target and on the whole path
  const auto [V, F] = voxel_surface(refined(hole_grid(2, 2), 2));
  const SurfaceGraph g = build_surface_graph(V, F);
  GrowingShortestPaths reused(g);
  for (auto [source, target] : {std::pair{0, g.vertex_count - 1}, {5, 17}, {g.vertex_count / 2, 3}, {17, 5}}) {
    reused.clear();
    reused.add_sources({source}, {target});
    const ShortestPaths fresh = shortest_paths(g, {source});
    EXPECT_DOUBLE_EQ(reused.paths().distance[target], fresh.distance[target]);
    EXPECT_EQ(reused.paths().path_to_source(target), fresh.path_to_source(target));
    for (int v = 0; v < g.vertex_count; ++v) EXPECT_GE(reused.paths().distance[v], fresh.distance[v]) << v;
  }
  // The loops' search blocks each new loop's edges on the one edge graph (set_weight): the same distances and the
  // same paths (ties included) as a search built with those weights, and the same again once they are given back.
  std::vector<double> weights = g.edge_length;
  for (int e = 0; e < g.edge_count(); e += 3) {
    weights[e] = kBlocked;
    reused.set_weight(e, kBlocked);
  }
  for (auto [source, target] : {std::pair{0, g.vertex_count - 1}, {g.vertex_count / 2, 3}}) {
    reused.clear();
    reused.add_sources({source}, {target});
    const ShortestPaths fresh = shortest_paths(g, {source}, weights);
    EXPECT_DOUBLE_EQ(reused.paths().distance[target], fresh.distance[target]);
    EXPECT_EQ(reused.paths().path_to_source(target), fresh.path_to_source(target));
  }
  for (int e = 0; e < g.edge_count(); e += 3) reused.set_weight(e, g.edge_length[e]);
  reused.clear();
  reused.add_sources({0}, {g.vertex_count - 1});
  EXPECT_EQ(reused.paths().path_to_source(g.vertex_count - 1),
            shortest_paths(g, {0}).path_to_source(g.vertex_count - 1));
  GrowingShortestPaths sparse(g, weights);  // an edge blocked at construction has no arcs to give a weight to
  EXPECT_THROW(sparse.set_weight(0, 1.0), std::invalid_argument);
  EXPECT_THROW(sparse.set_weight(-1, kBlocked), std::out_of_range);
}

}  // namespace
}  // namespace genusmap::test
