// Handle removal's pieces checked on their geometry: the template disk of a cap is a disk of positive triangles with
// the rim it was asked for, a Poisson cap stays on the rim and bulges the way its departures ask, and removing the
// handles of a plate with a hole and of bob leaves a closed genus-0 positive mesh and one closed genus-0 negative
// per handle from which the Booleans make the surface again.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <set>

#include "genusmap/cut/fill_holes.h"
#include "genusmap/geometry/degenerate_faces.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/sphere/mesh_booleans.h"
#include "genusmap/sphere/poisson_cap.h"
#include "genusmap/sphere/remove_handles.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

double disk_area(const DiskCap& cap, int f) {
  const Eigen::RowVector2d a = cap.disk.row(cap.faces(f, 0)), b = cap.disk.row(cap.faces(f, 1)),
                           c = cap.disk.row(cap.faces(f, 2));
  return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
}

TEST(HandleRemoval, TheCapTemplateIsADiskOfPositiveTriangles) {
  for (int m : {3, 5, 7, 12, 40, 200}) {
    std::vector<double> angles;
    for (int k = 0; k < m; ++k) angles.push_back(2.0 * M_PI * (k + 0.4 * std::sin(k)) / m + 0.3 / m);
    const DiskCap cap = disk_cap(angles);
    ASSERT_EQ(cap.boundary, m);
    for (int k = 0; k < m; ++k) EXPECT_NEAR(cap.disk.row(k).norm(), 1.0, 1e-12);
    for (Eigen::Index v = m; v < cap.disk.rows(); ++v) EXPECT_LT(cap.disk.row(v).norm(), 1.0);
    for (int f = 0; f < cap.faces.rows(); ++f) EXPECT_GT(disk_area(cap, f), 0.0) << "m " << m << " face " << f;
    RowMatrixX3d flat = RowMatrixX3d::Zero(cap.disk.rows(), 3);
    flat.leftCols(2) = cap.disk;
    const SurfaceGraph graph = build_surface_graph(flat, cap.faces);
    EXPECT_EQ(euler_characteristic(graph), 1) << "m " << m;
    const auto loops = boundary_loops(graph);
    ASSERT_EQ(loops.size(), 1u);
    EXPECT_EQ(static_cast<int>(loops[0].size()), m);
  }
  EXPECT_THROW(disk_cap({0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(disk_cap({0.0, 2.0, 1.0}), std::invalid_argument);
}

TEST(HandleRemoval, APoissonCapKeepsItsRimAndBulgesAsAsked) {
  const int m = 24;
  RowMatrixX3d rim(m, 3);
  for (int k = 0; k < m; ++k) rim.row(k) << 2.0 * std::cos(2.0 * M_PI * k / m), std::sin(2.0 * M_PI * k / m), 0.5;
  const RowMatrixX3d none = RowMatrixX3d::Zero(m, 3);
  const PoissonCap flat = poisson_cap(rim, none, 1.0);
  EXPECT_EQ(flat.bulge, 0.0);
  EXPECT_TRUE(flat.positions.topRows(m).isApprox(rim));
  for (Eigen::Index v = m; v < flat.positions.rows(); ++v) EXPECT_NEAR(flat.positions(v, 2), 0.5, 1e-12);
  // departures up, out of the plane at 45 degrees: a dome above it, within the apex bound
  RowMatrixX3d up(m, 3);
  for (int k = 0; k < m; ++k) up.row(k) = Eigen::RowVector3d(-rim(k, 0), -rim(k, 1), 1.0).normalized();
  const PoissonCap dome = poisson_cap(rim, up, 0.4);
  EXPECT_GT(dome.bulge, 0.0);
  double top = 0.0;
  for (Eigen::Index v = m; v < dome.positions.rows(); ++v) {
    EXPECT_GT(dome.positions(v, 2), 0.5);
    top = std::max(top, dome.positions(v, 2) - 0.5);
  }
  EXPECT_LE(top, 0.4 + 1e-9);
  // every cap triangle faces the way of a counter-clockwise rim (+z)
  for (Eigen::Index f = 0; f < dome.faces.rows(); ++f) {
    const Eigen::RowVector3d a = dome.positions.row(dome.faces(f, 0)), b = dome.positions.row(dome.faces(f, 1)),
                             c = dome.positions.row(dome.faces(f, 2));
    EXPECT_GT((b - a).cross(c - a).z(), 0.0);
  }
}

TEST(HandleRemoval, ACapOnTheOutlineOfALongBentRimIsAHeightFieldThatCannotFold) {
  // 200 rim vertices around a thin crescent (a half annulus 8 times longer than wide), bent up at its ends, as a
  // fine mesh's narrow strip around a curved hole leaves them
  const int half = 100, m = 2 * half;
  RowMatrixX3d rim(m, 3);
  for (int i = 0; i < half; ++i) {
    const double t = M_PI * i / (half - 1);
    rim.row(i) << 4.0 * std::cos(t), 4.0 * std::sin(t), 0.05 * std::pow(4.0 * std::cos(t), 2);
    rim.row(m - 1 - i) << 3.5 * std::cos(t), 3.5 * std::sin(t), 0.05 * std::pow(3.5 * std::cos(t), 2);
  }
  Eigen::RowVector3d area = Eigen::RowVector3d::Zero();
  const Eigen::RowVector3d centre = rim.colwise().mean();
  for (int k = 0; k < m; ++k) area += (rim.row(k) - centre).cross(rim.row((k + 1) % m) - centre);
  const RowMatrixX3d none = RowMatrixX3d::Zero(m, 3);
  for (const double dome : {0.0, 1.0}) {
    RowMatrixX3d up(m, 3);
    for (int k = 0; k < m; ++k) up.row(k) = Eigen::RowVector3d(0.0, -rim(k, 1), 1.0).normalized();
    const PoissonCap cap = poisson_cap(rim, dome > 0.0 ? up : none, 0.3, dome, CapTemplate::outline);
    ASSERT_EQ(cap.boundary, m);
    EXPECT_TRUE(cap.positions.topRows(m).isApprox(rim));
    EXPECT_GT(cap.positions.rows(), 2 * m);
    EXPECT_FALSE(self_intersects(cap.positions, cap.faces));
    const SurfaceGraph graph = build_surface_graph(cap.positions, cap.faces);
    EXPECT_EQ(euler_characteristic(graph), 1);
    ASSERT_EQ(boundary_loops(graph).size(), 1u);
    // a height field over the rim's plane: every face turned the same way as the rim's vector area
    for (Eigen::Index f = 0; f < cap.faces.rows(); ++f) {
      const Eigen::RowVector3d a = cap.positions.row(cap.faces(f, 0)), b = cap.positions.row(cap.faces(f, 1)),
                               c = cap.positions.row(cap.faces(f, 2));
      EXPECT_GT((b - a).cross(c - a).dot(area), 0.0) << "dome " << dome << " face " << f;
    }
  }
  // the round template fitted by one similarity turns faces over on this rim
  const PoissonCap round = poisson_cap(rim, none, 0.3, 0.0, CapTemplate::round);
  int turned = 0;
  for (Eigen::Index f = 0; f < round.faces.rows(); ++f) {
    const Eigen::RowVector3d a = round.positions.row(round.faces(f, 0)), b = round.positions.row(round.faces(f, 1)),
                             c = round.positions.row(round.faces(f, 2));
    turned += (b - a).cross(c - a).dot(area) > 0.0 ? 0 : 1;
  }
  EXPECT_GT(turned, 0);
}

void expect_closed_genus_zero(const TriangleSurface& s, int components) {
  const SurfaceGraph graph = build_surface_graph(s.positions, s.faces);
  for (int e = 0; e < graph.edge_count(); ++e) ASSERT_FALSE(graph.is_boundary(e));
  EXPECT_EQ(face_components(graph), components);
  EXPECT_EQ(euler_characteristic(graph), 2 * components);
  EXPECT_FALSE(self_intersects(s.positions, s.faces));
}

TEST(HandleRemoval, APlateWithAHoleAndBobComeApartAndBackTogether) {
  std::set<Cell> plate;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      if (x != 1 || y != 1) plate.insert({x, y, 0});
  const auto [PV, PF] = voxel_surface(plate);
  const Mesh plate_mesh = build_mesh(PV, PF);
  const Mesh bob = analyse_file("bob_small.ply").mesh;
  for (const Mesh* mesh : {&plate_mesh, &bob}) {
    const HandleRemovalResult r = remove_handles(*mesh);
    EXPECT_EQ(r.genus, 1);
    ASSERT_EQ(r.negatives.size(), 1u);
    expect_closed_genus_zero(r.positive, 1);
    expect_closed_genus_zero(r.negatives[0], 1);
    EXPECT_TRUE(r.reconstruction.ok) << r.reconstruction.error;
    EXPECT_EQ(r.reconstruction.genus, 1);
    EXPECT_LE(r.reconstruction.hausdorff_ratio, 1e-9);
    for (Eigen::Index v = 0; v < r.vertex_piece.size(); ++v) EXPECT_GE(r.vertex_piece[v], 0);
  }
}

// Rounds that take nothing off draw loops on the same surface again, and reuse its shortest-cycle candidates: the
// pieces are those of the rounds that draw them anew each time. couplingdown's later rounds take the shortest-cycle
// route on the same surface four times.
TEST(HandleRemoval, ReusedShortCyclesGiveThePiecesOfCyclesDrawnAnew) {
  const Mesh mesh = analyse_file("couplingdown.off").mesh;
  HandleRemovalOptions reused, anew;
  reused.reconstruction = anew.reconstruction = false;
  anew.reuse_short_cycles = false;
  const HandleRemovalResult a = remove_handles(mesh, reused), b = remove_handles(mesh, anew);
  auto same = [](const TriangleSurface& x, const TriangleSurface& y) {
    return x.positions.rows() == y.positions.rows() && x.faces.rows() == y.faces.rows() && x.positions == y.positions &&
           x.faces == y.faces;
  };
  ASSERT_EQ(a.negatives.size(), 9u);
  ASSERT_EQ(b.negatives.size(), a.negatives.size());
  EXPECT_TRUE(same(a.positive, b.positive));
  for (size_t i = 0; i < a.negatives.size(); ++i) {
    EXPECT_TRUE(same(a.negatives[i], b.negatives[i])) << i;
    EXPECT_EQ(a.handles[i].loop, b.handles[i].loop) << i;
  }
}

// A 3 x 3 x 1 block of voxels, as one closed surface.
TriangleSurface block() {
  std::set<Cell> cells;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) cells.insert({x, y, 0});
  const auto [V, F] = voxel_surface(cells);
  return {V, F};
}

TEST(HandleRemoval, TheHausdorffDistanceSamplesWhereTheSurfacesDifferAndCountsTheFacesTheyShare) {
  const TriangleSurface a = block();
  EXPECT_EQ(hausdorff_distance(a, a, 0.05), 0.0);
  // One corner pushed out along its diagonal by 0.01: its normal cone holds the diagonal, so the pushed corner lies
  // exactly 0.01 from the block, and every other point of either surface nearer to the other.
  Eigen::Index corner = 0;
  for (Eigen::Index v = 1; v < a.positions.rows(); ++v)
    if (a.positions.row(v).sum() > a.positions.row(corner).sum()) corner = v;
  TriangleSurface pushed = a;
  pushed.positions.row(corner) += 0.01 * Eigen::RowVector3d::Ones().normalized();
  EXPECT_NEAR(hausdorff_distance(pushed, a, 0.05), 0.01, 1e-15);
  EXPECT_NEAR(hausdorff_distance(a, pushed, 0.05), 0.01, 1e-15);
  // Moved as a whole by 0.01 along x: no face is shared, every face is sampled.
  TriangleSurface moved = a;
  moved.positions.col(0).array() += 0.01;
  EXPECT_NEAR(hausdorff_distance(moved, a, 0.05), 0.01, 1e-15);
  // Far from the origin and off in the last bit of every coordinate (as positions scaled back from a normalised
  // frame are): the faces are found alike and count with their corners' largest offset (a sample would see only the
  // offset across its face, less than that).
  TriangleSurface far = a, off = a;
  far.positions.rowwise() += Eigen::RowVector3d(1e4, -2e4, 3e4);
  for (Eigen::Index v = 0; v < far.positions.rows(); ++v)
    for (int c = 0; c < 3; ++c) off.positions(v, c) = std::nextafter(far.positions(v, c), (v + c) % 2 ? 1e9 : -1e9);
  const double rounding = (off.positions - far.positions).rowwise().norm().maxCoeff();
  ASSERT_GT(rounding, 0.0);
  EXPECT_EQ(hausdorff_distance(off, far, 0.05), rounding);
}

double enclosed_volume(const TriangleSurface& s) {
  double six = 0.0;
  for (Eigen::Index f = 0; f < s.faces.rows(); ++f)
    six += s.positions.row(s.faces(f, 0)).dot(s.positions.row(s.faces(f, 1)).cross(s.positions.row(s.faces(f, 2))));
  return six / 6.0;
}

// The boundary of unit cubes, outward.
TriangleSurface voxels(const std::set<Cell>& cells) {
  const auto [V, F] = voxel_surface(cells);
  TriangleSurface s{V, F};
  if (enclosed_volume(s) < 0.0) s.faces.col(1).swap(s.faces.col(2));
  return s;
}

TEST(HandleRemoval, OperandsApartAreCombinedTogetherIntoTheSameSolidAsOneByOne) {
  std::set<Cell> slab;
  for (int x = 0; x < 7; ++x)
    for (int y = 0; y < 7; ++y)
      for (int z = 0; z < 3; ++z) slab.insert({x, y, z});
  const TriangleSurface block = voxels(slab);
  ASSERT_NEAR(enclosed_volume(block), 147.0, 1e-9);
  // Five cavities (two of them side by side: their boxes meet) and two cubes on top (each on a face of the block),
  // in turns, then one of the side-by-side cavities filled again: the union must follow that difference.
  std::vector<SolidStep> steps;
  for (const auto& [c, add] : std::vector<std::pair<Cell, bool>>{{{1, 1, 1}, false},
                                                                 {{1, 1, 3}, true},
                                                                 {{5, 1, 1}, false},
                                                                 {{5, 5, 3}, true},
                                                                 {{3, 5, 1}, false},
                                                                 {{3, 3, 1}, false},
                                                                 {{4, 3, 1}, false},
                                                                 {{3, 3, 1}, true}})
    steps.push_back({voxels({c}), add});
  const BooleanResult together = solid_combination(block, steps);
  ASSERT_TRUE(together.ok) << together.error;
  TriangleSurface one_by_one = block;
  for (const SolidStep& step : steps) {
    const BooleanResult next = solid_combination(one_by_one, {step});
    ASSERT_TRUE(next.ok) << next.error;
    one_by_one = next.surface;
  }
  EXPECT_NEAR(enclosed_volume(together.surface), 147.0 - 5.0 + 2.0 + 1.0, 1e-9);
  EXPECT_NEAR(enclosed_volume(one_by_one), 147.0 - 5.0 + 2.0 + 1.0, 1e-9);
  // the outside and four single cavities
  EXPECT_EQ(face_components(build_surface_graph(together.surface.positions, together.surface.faces)), 5);
  EXPECT_LE(hausdorff_distance(together.surface, one_by_one, 0.05), 1e-12);
}

TEST(HandleRemoval, BooleansRefuseADegenerateFaceOfAnyOperandByName) {
  std::set<Cell> two{{0, 0, 0}, {1, 0, 0}};
  TriangleSurface block = voxels(two);
  const TriangleSurface cube = voxels({{0, 0, 1}});
  ASSERT_TRUE(solid_combination(block, {{cube, true}}).ok);
  EXPECT_EQ(first_degenerate_face(block.positions, block.faces), -1);
  // a corner moved onto the middle of its face's opposite side: exactly collinear (coordinates 0, 0.5, 1)
  TriangleSurface flat = cube;
  const int f = 3, a = flat.faces(f, 0), b = flat.faces(f, 1), c = flat.faces(f, 2);
  flat.positions.row(c) = 0.5 * (flat.positions.row(a) + flat.positions.row(b));
  EXPECT_EQ(first_degenerate_face(flat.positions, flat.faces), f);
  const BooleanResult refused = solid_combination(block, {{cube, true}, {flat, false, 7}});
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(refused.error.find("face 3 of part 7 is degenerate"), std::string::npos) << refused.error;
  const BooleanResult positive = solid_combination(flat, {{block, false}});
  EXPECT_NE(positive.error.find("of the positive is degenerate"), std::string::npos) << positive.error;
}

// An octahedron whose top vertex is moved onto the middle of the edge (+x, +y): its top faces lie flat, the face
// (+x, +y, top) has collinear corners.
TriangleSurface flattened_octahedron() {
  TriangleSurface s;
  s.positions.resize(6, 3);
  s.positions << 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 0.5, 0.5, 0, 0, 0, -1;
  s.faces.resize(8, 3);
  s.faces << 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4, 1, 0, 5, 2, 1, 5, 3, 2, 5, 0, 3, 5;
  return s;
}

TEST(HandleRemoval, AFaceWithCollinearCornersIsFlippedIntoTwoTrianglesOverTheSamePoints) {
  TriangleSurface s = flattened_octahedron();
  ASSERT_EQ(first_degenerate_face(s.positions, s.faces), 0);
  const double volume = enclosed_volume(s);
  const DegenerateFlips flips = flip_degenerate_faces({s.positions}, s.faces);
  EXPECT_EQ(flips.flips, 1);
  EXPECT_EQ(flips.first, 0);
  EXPECT_EQ(flips.unresolved, -1);
  EXPECT_EQ(first_degenerate_face(s.positions, s.faces), -1);
  EXPECT_NEAR(enclosed_volume(s), volume, 1e-15);                    // the same solid
  const SurfaceGraph g = build_surface_graph(s.positions, s.faces);  // throws unless manifold and oriented
  EXPECT_EQ(euler_characteristic(g), 2);
  for (int e = 0; e < g.edge_count(); ++e) EXPECT_FALSE(g.is_boundary(e));
  // the rows follow the faces they lie in: both triangles of the flip lie in the neighbour (row 4) across (+x, +y)
  TriangleSurface t = flattened_octahedron();
  std::vector<int> origin{10, 11, 12, 13, 14, 15, 16, 17};
  const DegenerateFlips named = flip_degenerate_faces({t.positions}, t.faces, &origin);
  EXPECT_EQ(named.first, 10);
  EXPECT_EQ(origin, (std::vector<int>{14, 11, 12, 13, 14, 15, 16, 17}));
  // two corners on one point: no flip mends it
  TriangleSurface pinched = flattened_octahedron();
  pinched.positions.row(4) = pinched.positions.row(0);
  EXPECT_GE(flip_degenerate_faces({pinched.positions}, pinched.faces).unresolved, 0);
  // also when its faces name no input face (a hole's cone): the row is what tells it is there
  std::vector<int> none(8, -1);
  EXPECT_GE(flip_degenerate_faces({pinched.positions}, pinched.faces, &none).unresolved, 0);
}

TEST(HandleRemoval, TwoCrossingFacesAreNamed) {
  const TriangleSurface a = voxels({{0, 0, 0}});
  TriangleSurface b = voxels({{0, 0, 0}});
  b.positions.rowwise() += Eigen::RowVector3d(0.5, 0.25, 0.125);
  EXPECT_EQ(intersecting_faces(a.positions, a.faces), (std::array<int, 2>{-1, -1}));
  RowMatrixX3d V(a.positions.rows() + b.positions.rows(), 3);
  V << a.positions, b.positions;
  RowMatrixX3i F(a.faces.rows() + b.faces.rows(), 3);
  F << a.faces, b.faces.array() + static_cast<int>(a.positions.rows());
  const std::array<int, 2> pair = intersecting_faces(V, F);
  ASSERT_GE(pair[0], 0);
  // one face of each cube
  EXPECT_NE(pair[0] < a.faces.rows(), pair[1] < a.faces.rows());
  EXPECT_TRUE(self_intersects(V, F));
}

// With the faces before `first_new` known to be free of intersections, only the new faces' surroundings are tested:
// a new cube crossing an old one is found, one beside it is not, and two old cubes crossing far from the new faces
// are not looked at (the caller's promise).
TEST(HandleRemoval, NewFacesAreTestedAgainstTheirSurroundings) {
  auto joined = [](const std::vector<Eigen::RowVector3d>& offsets) {
    const TriangleSurface cube = voxels({{0, 0, 0}});
    const Eigen::Index n = cube.positions.rows(), m = cube.faces.rows();
    TriangleSurface out;
    out.positions.resize(n * static_cast<Eigen::Index>(offsets.size()), 3);
    out.faces.resize(m * static_cast<Eigen::Index>(offsets.size()), 3);
    for (size_t i = 0; i < offsets.size(); ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      out.positions.middleRows(k * n, n) = cube.positions.rowwise() + offsets[i];
      out.faces.middleRows(k * m, m) = cube.faces.array() + static_cast<int>(k * n);
    }
    return out;
  };
  const Eigen::Index m = voxels({{0, 0, 0}}).faces.rows();
  const Eigen::RowVector3d x(20, 0, 0);  // old cubes elsewhere: the new one is a fifth of the faces
  const TriangleSurface crossing = joined({{0, 0, 0}, x, 2 * x, 3 * x, {0.5, 0.25, 0.125}});
  const std::array<int, 2> pair = intersecting_faces(crossing.positions, crossing.faces, 4 * m);
  ASSERT_GE(pair[0], 0);
  EXPECT_TRUE(pair[0] >= 4 * m || pair[1] >= 4 * m);
  EXPECT_LT(std::min(pair[0], pair[1]), m);
  const TriangleSurface apart = joined({{0, 0, 0}, x, 2 * x, 3 * x, {3, 0, 0}});
  EXPECT_EQ(intersecting_faces(apart.positions, apart.faces, 4 * m), (std::array<int, 2>{-1, -1}));
  // old cubes 0 and 1 cross each other; the new cube is far from them
  const TriangleSurface far = joined({{0, 0, 0}, {0.5, 0.25, 0.125}, x, 2 * x, {10, 10, 10}});
  EXPECT_EQ(intersecting_faces(far.positions, far.faces, 4 * m), (std::array<int, 2>{-1, -1}));
  EXPECT_GE(intersecting_faces(far.positions, far.faces)[0], 0);
  // new faces that are a good part of the surface: everything is tested
  const TriangleSurface half = joined({{0, 0, 0}, {0.5, 0.25, 0.125}, {10, 10, 10}});
  EXPECT_GE(intersecting_faces(half.positions, half.faces, 2 * m)[0], 0);
}

TEST(HandleRemoval, ASurfaceWithHolesIsRefused) {
  const Mesh m = analyse_file("double-torus-3-holes.off").mesh;
  EXPECT_THROW(remove_handles(m), std::invalid_argument);
}

}  // namespace
}  // namespace genusmap::test
