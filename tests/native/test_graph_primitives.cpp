// Graph primitives, the hole caps and edge homology on generated surfaces: a grid disk, an annulus, a torus and two
// separate disks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "genusmap/cut/fill_holes.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/geometry/triangle_distances.h"
#include "genusmap/topology/edge_homology.h"

namespace genusmap {
namespace {

struct Grid {
  RowMatrixX3d V;
  RowMatrixX3i F;
};

// nu x nv quads, each split into two triangles, on a (u, v) parameter grid; a wrapped direction joins its last row
// of vertices to its first. No wrap: a disk; wrap u: an annulus (u around, v radial); both: a torus.
Grid grid(int nu, int nv, bool wrap_u, bool wrap_v) {
  const int cu = wrap_u ? nu : nu + 1, cv = wrap_v ? nv : nv + 1;
  Grid g;
  g.V.resize(cu * cv, 3);
  const double pi = std::acos(-1.0);
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) {
      const double s = 2.0 * pi * i / nu, t = 2.0 * pi * j / nv;
      if (wrap_u && wrap_v)
        g.V.row(j * cu + i) << (2.0 + std::cos(t)) * std::cos(s), (2.0 + std::cos(t)) * std::sin(s), std::sin(t);
      else if (wrap_u)
        g.V.row(j * cu + i) << (1.0 + j) * std::cos(s), (1.0 + j) * std::sin(s), 0.0;
      else
        g.V.row(j * cu + i) << i, j, 0.0;
    }
  auto id = [&](int i, int j) { return (j % cv) * cu + (i % cu); };
  g.F.resize(2 * nu * nv, 3);
  int f = 0;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      g.F.row(f++) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      g.F.row(f++) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  return g;
}

// Every step of a loop is a boundary edge that its face runs in the loop's direction.
void expect_oriented_boundary_loop(const SurfaceGraph& g, const Grid& m, const std::vector<int>& loop) {
  for (size_t k = 0; k < loop.size(); ++k) {
    const int a = loop[k], b = loop[(k + 1) % loop.size()];
    const int e = find_edge(g, a, b);
    ASSERT_GE(e, 0) << a << "-" << b;
    ASSERT_TRUE(g.is_boundary(e));
    const int f = std::max(g.edge_faces[e][0], g.edge_faces[e][1]);
    bool runs_a_to_b = false;
    for (int c = 0; c < 3; ++c) runs_a_to_b = runs_a_to_b || (m.F(f, c) == a && m.F(f, (c + 1) % 3) == b);
    EXPECT_TRUE(runs_a_to_b) << "face " << f << " does not run " << a << "->" << b;
  }
}

TEST(GraphPrimitives, BoundaryLoopOfADisk) {
  const Grid m = grid(4, 3, false, false);
  const SurfaceGraph g = build_surface_graph(m.V, m.F);
  const std::vector<std::vector<int>> loops = boundary_loops(g);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 14u);  // 2 * (4 + 3) boundary vertices
  expect_oriented_boundary_loop(g, m, loops[0]);
}

TEST(GraphPrimitives, BoundaryLoopsOfAnAnnulus) {
  const Grid m = grid(8, 2, true, false);
  const SurfaceGraph g = build_surface_graph(m.V, m.F);
  const std::vector<std::vector<int>> loops = boundary_loops(g);
  ASSERT_EQ(loops.size(), 2u);
  const std::set<int> inner(loops[0].begin(), loops[0].end()), outer(loops[1].begin(), loops[1].end());
  EXPECT_EQ(inner, (std::set<int>{0, 1, 2, 3, 4, 5, 6, 7}));  // ordered by their lowest vertex
  EXPECT_EQ(outer, (std::set<int>{16, 17, 18, 19, 20, 21, 22, 23}));
  for (const std::vector<int>& loop : loops) expect_oriented_boundary_loop(g, m, loop);
}

TEST(GraphPrimitives, ClosedSurfaceHasNoBoundary) {
  const Grid m = grid(6, 4, true, true);
  const SurfaceGraph g = build_surface_graph(m.V, m.F);
  EXPECT_TRUE(boundary_loops(g).empty());
  const std::vector<char> flags = boundary_vertices(g);
  EXPECT_EQ(std::count(flags.begin(), flags.end(), 1), 0);
}

TEST(GraphPrimitives, FaceComponentsOfTwoPieces) {
  const Grid a = grid(3, 2, false, false);
  Grid both;
  both.V.resize(2 * a.V.rows(), 3);
  both.V << a.V, a.V.rowwise() + Eigen::RowVector3d(10.0, 0.0, 0.0);
  both.F.resize(2 * a.F.rows(), 3);
  both.F << a.F, a.F.array() + static_cast<int>(a.V.rows());
  const SurfaceGraph g = build_surface_graph(both.V, both.F);
  std::vector<int> component;
  EXPECT_EQ(face_components(g, component), 2);
  EXPECT_EQ(face_components(g), 2);
  ASSERT_EQ(component.size(), static_cast<size_t>(both.F.rows()));
  for (int f = 0; f < both.F.rows(); ++f) EXPECT_EQ(component[f], f < a.F.rows() ? 0 : 1) << "face " << f;
  EXPECT_EQ(boundary_loops(g).size(), 2u);
  EXPECT_EQ(face_components(build_surface_graph(a.V, a.F)), 1);
}

TEST(GraphPrimitives, FindEdgeHitAndMiss) {
  const Grid m = grid(2, 2, false, false);  // vertices (i, j) -> j * 3 + i
  const SurfaceGraph g = build_surface_graph(m.V, m.F);
  const int e = find_edge(g, 0, 1);
  ASSERT_GE(e, 0);
  EXPECT_EQ(g.edge_vertices[e], (std::array<int, 2>{0, 1}));
  EXPECT_EQ(find_edge(g, 1, 0), e);
  const int diagonal = find_edge(g, 4, 0);  // the quads are split along (i, j) - (i + 1, j + 1)
  ASSERT_GE(diagonal, 0);
  EXPECT_EQ(g.edge_vertices[diagonal], (std::array<int, 2>{0, 4}));
  EXPECT_EQ(find_edge(g, 1, 3), -1);  // the other diagonal
  EXPECT_EQ(find_edge(g, 0, 8), -1);
  EXPECT_EQ(find_edge(g, 0, 0), -1);
}

TEST(GraphPrimitives, EulerCharacteristicOfATorusAndADisk) {
  const Grid torus = grid(6, 4, true, true);
  EXPECT_EQ(euler_characteristic(build_surface_graph(torus.V, torus.F)), 0);
  const Grid disk = grid(5, 3, false, false);
  EXPECT_EQ(euler_characteristic(build_surface_graph(disk.V, disk.F)), 1);
  const Grid annulus = grid(8, 2, true, false);
  EXPECT_EQ(euler_characteristic(build_surface_graph(annulus.V, annulus.F)), 0);
}

TEST(GraphPrimitives, BoundaryVertexFlags) {
  const Grid m = grid(3, 3, false, false);  // 4 x 4 vertices: the inner 2 x 2 are not on the boundary
  const SurfaceGraph g = build_surface_graph(m.V, m.F);
  const std::vector<char> flags = boundary_vertices(g);
  ASSERT_EQ(flags.size(), 16u);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const bool border = i == 0 || j == 0 || i == 3 || j == 3;
      EXPECT_EQ(flags[j * 4 + i], border ? 1 : 0) << "vertex (" << i << ", " << j << ")";
    }
}

// Closing both holes of an annulus gives a sphere, closing one a disk; the cones keep the orientation (the graph of
// the closed surface builds, which it does not when two faces run an edge the same way) and sit at the loops' centres.
TEST(CapHoles, ConesCloseTheChosenLoops) {
  const Grid m = grid(8, 2, true, false);
  const SurfaceGraph g = build_surface_graph(m.V, m.F);
  const std::vector<std::vector<int>> loops = boundary_loops(g);
  ASSERT_EQ(loops.size(), 2u);

  const FilledSurface both = fill_holes(m.V, m.F, g);
  EXPECT_EQ(both.original_vertices, 24);
  EXPECT_EQ(both.cones, 2);
  ASSERT_EQ(both.positions.rows(), 26);
  ASSERT_EQ(both.faces.rows(), m.F.rows() + 16);
  EXPECT_TRUE(both.positions.topRows(24).isApprox(m.V));
  EXPECT_TRUE(both.faces.topRows(m.F.rows()) == m.F);
  EXPECT_LT(both.positions.row(24).norm(), 1e-12);  // the inner circle's centre
  EXPECT_LT(both.positions.row(25).norm(), 1e-12);
  const SurfaceGraph closed = build_surface_graph(both.positions, both.faces);
  EXPECT_TRUE(boundary_loops(closed).empty());
  EXPECT_EQ(euler_characteristic(closed), 2);
  EXPECT_EQ(face_components(closed), 1);
  for (Eigen::Index f = m.F.rows(); f < both.faces.rows(); ++f)
    EXPECT_EQ(both.faces(f, 2), f < m.F.rows() + 8 ? 24 : 25) << "cone face " << f;

  const FilledSurface one = cap_holes(m.V, m.F, {loops[1]});
  EXPECT_EQ(one.cones, 1);
  const SurfaceGraph disk = build_surface_graph(one.positions, one.faces);
  ASSERT_EQ(boundary_loops(disk).size(), 1u);
  EXPECT_EQ(boundary_loops(disk)[0], loops[0]);
  EXPECT_EQ(euler_characteristic(disk), 1);

  const FilledSurface none = cap_holes(m.V, m.F, {});
  EXPECT_EQ(none.cones, 0);
  EXPECT_TRUE(none.faces == m.F);
}

TEST(CapHoles, RejectsLoopsThatAreNotHoles) {
  const Grid m = grid(2, 2, false, false);
  try {
    cap_holes(m.V, m.F, {{0, 1}});
    ADD_FAILURE() << "a two-vertex loop was capped";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cap_holes: loop 0 has 2 vertices (a hole needs at least 3)");
  }
  try {
    cap_holes(m.V, m.F, {{0, 1, 2}, {0, 1, 9}});
    ADD_FAILURE() << "a loop with a vertex out of range was capped";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "cap_holes: loop 1 has vertex 9, not one of the surface's 9");
  }
}

// The edges of a closed path of grid vertices (i, j).
std::vector<int> path_edges(const SurfaceGraph& g, const std::vector<int>& vertices) {
  std::vector<int> edges;
  for (size_t k = 0; k < vertices.size(); ++k) {
    edges.push_back(find_edge(g, vertices[k], vertices[(k + 1) % vertices.size()]));
    EXPECT_GE(edges.back(), 0);
  }
  return edges;
}

TEST(EdgeHomology, ClassesOfLoopsOnATorus) {
  const int nu = 6, nv = 4;
  const Grid torus = grid(nu, nv, true, true);
  const SurfaceGraph g = build_surface_graph(torus.V, torus.F);
  const EdgeHomology h = edge_homology(g);
  ASSERT_EQ(h.genus, 1);
  ASSERT_EQ(h.words, 1);
  auto cls = [&](const std::vector<int>& edges) {
    uint64_t c = 0;
    for (int e : edges) c ^= h.of(e)[0];
    return c;
  };
  for (int f = 0; f < g.face_count; ++f)  // every face bounds
    EXPECT_EQ(cls({g.face_edges[f][0], g.face_edges[f][1], g.face_edges[f][2]}), 0u) << f;
  auto meridian = [&](int i) {  // around the tube
    std::vector<int> v;
    for (int j = 0; j < nv; ++j) v.push_back(j * nu + i);
    return path_edges(g, v);
  };
  auto longitude = [&](int j) {  // around the hole
    std::vector<int> v;
    for (int i = 0; i < nu; ++i) v.push_back(j * nu + i);
    return path_edges(g, v);
  };
  EXPECT_NE(cls(meridian(0)), 0u);
  EXPECT_NE(cls(longitude(0)), 0u);
  EXPECT_NE(cls(meridian(0)), cls(longitude(0)));
  EXPECT_EQ(cls(meridian(0)), cls(meridian(3)));  // parallel loops are homologous
  EXPECT_EQ(cls(longitude(1)), cls(longitude(2)));

  // The span of the loops cut so far, against an independent search of the cut surface: a loop disjoint from them
  // keeps the surface connected exactly when its class is not in the span.
  HomologySpan span(g, h);
  EXPECT_FALSE(span.spans(meridian(0)));
  EXPECT_TRUE(keeps_connected(g, std::vector<char>(static_cast<size_t>(g.edge_count()), 0), {0, nu, 2 * nu, 3 * nu}));
  span.add(meridian(0));
  EXPECT_EQ(span.rank(), 1);
  std::vector<char> cut(static_cast<size_t>(g.edge_count()), 0);
  for (int e : meridian(0)) cut[e] = 1;
  EXPECT_TRUE(span.spans(meridian(3)));
  EXPECT_FALSE(keeps_connected(g, cut, {3, nu + 3, 2 * nu + 3, 3 * nu + 3}));
  EXPECT_FALSE(span.spans(longitude(2)));  // it crosses the meridian, so only the class says anything here
  // a loop through a vertex of the others closes more cycles of their union: meridian 0 and longitude 0 share
  // vertex 0, and their union's cycles span everything
  span.add(longitude(0));
  EXPECT_EQ(span.rank(), 2);
  EXPECT_TRUE(span.spans(longitude(2)));
  span.clear();
  EXPECT_EQ(span.rank(), 0);
  EXPECT_FALSE(span.spans(meridian(3)));

  // Paths through vertices of L, against the search of the cut surface: the longitude through the meridian's vertex
  // 0 crosses it, and the cut along both is one disk; a second meridian through the longitude's vertex 3 then cuts
  // that disk in two.
  auto vertices_of = [&](const std::vector<int>& edges, int first) {
    std::vector<int> v{first};
    for (size_t k = 0; k + 1 < edges.size(); ++k) v.push_back(g.other_vertex(edges[k], v.back()));
    return v;
  };
  std::vector<char> seam(static_cast<size_t>(g.edge_count()), 0);
  auto agree = [&](const std::vector<int>& edges, int first, bool expected) {
    const std::vector<int> path = vertices_of(edges, first);
    EXPECT_EQ(span.keeps_parts(path, edges), expected);
    EXPECT_EQ(keeps_connected(g, seam, path), expected);
  };
  span.add(meridian(0));
  for (int e : meridian(0)) seam[e] = 1;
  EXPECT_TRUE(span.connected());
  agree(longitude(0), 0, true);
  agree(meridian(3), 3, false);  // disjoint and parallel
  span.add(longitude(0));
  for (int e : longitude(0)) seam[e] = 1;
  EXPECT_TRUE(span.connected());
  agree(meridian(3), 3, false);
  agree(longitude(2), 2 * nu, false);  // through the meridian's vertex at j = 2
}

TEST(EdgeHomology, RefusesSurfacesThatAreNotClosed) {
  const Grid disk = grid(4, 3, false, false), annulus = grid(6, 2, true, false);
  EXPECT_THROW(edge_homology(build_surface_graph(disk.V, disk.F)), std::invalid_argument);
  EXPECT_THROW(edge_homology(build_surface_graph(annulus.V, annulus.F)), std::invalid_argument);
}

TEST(TriangleDistances, EachPointGetsItsDistanceToTheNearestTriangle) {
  // the unit square in z = 0 as two triangles, and a zero-area triangle far off that must not count
  RowMatrixX3d V(7, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 5, 5, 6, 6, 6, 7, 7, 7;
  RowMatrixX3i F(3, 3);
  F << 0, 1, 2, 0, 2, 3, 4, 5, 6;
  RowMatrixX3d X(5, 3);
  X << 0.5, 0.5, 0.3,    // above the square
      0.25, 0.75, -2.0,  // below it
      2.0, 0.5, 0.0,     // beside an edge, in its plane
      2.0, 2.0, 1.0,     // off a corner
      6.0, 6.0, 6.0;     // on the zero-area triangle only
  const Eigen::VectorXd d = distances_to_triangles(X, V, F);
  ASSERT_EQ(d.size(), 5);
  EXPECT_NEAR(d[0], 0.3, 1e-15);
  EXPECT_NEAR(d[1], 2.0, 1e-15);
  EXPECT_NEAR(d[2], 1.0, 1e-15);
  EXPECT_NEAR(d[3], std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(d[4], std::sqrt(2.0 * 25.0 + 36.0), 1e-12);  // to the corner (1, 1, 0)
  const RowMatrixX3i only_degenerate = F.bottomRows(1);
  EXPECT_TRUE(std::isinf(distances_to_triangles(X, V, only_degenerate)[0]));
  RowMatrixX3i bad = F;
  bad(1, 2) = 7;
  EXPECT_THROW(distances_to_triangles(X, V, bad), std::invalid_argument);
  RowMatrixX3d nan = X;
  nan(2, 1) = std::nan("");
  EXPECT_THROW(distances_to_triangles(nan, V, F), std::invalid_argument);
}

}  // namespace
}  // namespace genusmap
