// Bad input is refused with a message that names the problem and where, or repaired and reported.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "genusmap/topology/polygon_numbering.h"
#include "genusmap/uv/unwrap.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

RowMatrixX3d tetra_vertices() {
  RowMatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  return V;
}
RowMatrixX3i tetra_faces() {
  RowMatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  return F;
}

std::string error_of(const RowMatrixX3d& V, const RowMatrixX3i& F, const MeshBuildOptions& o = {}) {
  try {
    build_mesh(V, F, o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Validation, OutOfRangeIndexNamesFaceAndVertex) {
  RowMatrixX3i F = tetra_faces();
  F(2, 1) = 99999;
  EXPECT_EQ(error_of(tetra_vertices(), F), "face 2 (1, 99999, 3) uses vertex 99999 but the mesh has 4 vertices");
  F(2, 1) = -1;
  EXPECT_NE(error_of(tetra_vertices(), F).find("uses vertex -1"), std::string::npos);
}

TEST(Validation, NonFiniteCoordinateNamesVertex) {
  RowMatrixX3d V = tetra_vertices();
  V(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(error_of(V, tetra_faces()).find("vertex 3 has a non-finite coordinate"), std::string::npos);
  V(3, 1) = std::numeric_limits<double>::infinity();
  EXPECT_NE(error_of(V, tetra_faces()).find("vertex 3"), std::string::npos);
}

// A vertex no face uses takes no part in the surface: a non-finite one is left out with the other unreferenced
// vertices (and said so), not a reason to refuse the mesh; nor does a far one set the weld distance.
TEST(Validation, UnusedVerticesAreLeftOutWhateverTheirCoordinates) {
  RowMatrixX3d V(6, 3);
  V << tetra_vertices(), std::numeric_limits<double>::quiet_NaN(), 0, 0, 1e6, 0, 0;
  for (bool weld : {false, true}) {
    MeshBuildOptions options;
    options.weld = weld;
    const Mesh mesh = build_mesh(V, tetra_faces(), options);
    EXPECT_EQ(mesh.vertex_count(), 4) << weld;
    EXPECT_TRUE(mesh.positions.allFinite());
    EXPECT_TRUE(mesh.findings.repairs.empty()) << mesh.findings.repairs[0].message;  // nothing welded
    const Finding* unused = find_kind(mesh.findings.warnings, "unreferenced_vertex");
    ASSERT_NE(unused, nullptr);
    EXPECT_EQ(unused->message,
              "2 vertex/vertices are used by no face (1 of them with a non-finite coordinate); first: vertex 4");
    EXPECT_EQ(analyze_topology(mesh).genus, 0);
  }
  V(0, 2) = std::numeric_limits<double>::infinity();  // a vertex the faces use is still refused
  EXPECT_EQ(error_of(V, tetra_faces()), "vertex 0 has a non-finite coordinate (0, 0, inf)");
}

TEST(Validation, EmptyInput) {
  EXPECT_EQ(error_of(RowMatrixX3d(0, 3), RowMatrixX3i(0, 3)), "the mesh has no vertices");
  EXPECT_EQ(error_of(tetra_vertices(), RowMatrixX3i(0, 3)), "the mesh has no faces");
}

TEST(Validation, AllDegenerateFacesAreRefused) {
  RowMatrixX3i F(2, 3);
  F << 0, 0, 1, 2, 3, 3;
  const std::string e = error_of(tetra_vertices(), F);
  EXPECT_NE(e.find("no valid face left"), std::string::npos) << e;
  EXPECT_NE(e.find("face 0 (0, 0, 1)"), std::string::npos) << e;
}

TEST(Validation, DegenerateAndDuplicateFacesAreDroppedAndReported) {
  RowMatrixX3i F(6, 3);
  F << tetra_faces(), 1, 1, 2, 2, 1, 0;  // face 4 repeats a vertex, face 5 duplicates face 0 reversed
  const Mesh mesh = build_mesh(tetra_vertices(), F);
  const Finding* degenerate = find_kind(mesh.findings.repairs, "degenerate_face");
  const Finding* duplicate = find_kind(mesh.findings.repairs, "duplicate_face");
  ASSERT_NE(degenerate, nullptr);
  ASSERT_NE(duplicate, nullptr);
  EXPECT_EQ(degenerate->example, 4);
  EXPECT_EQ(duplicate->example, 5);
  EXPECT_EQ(mesh.face_count(), 4);
  EXPECT_EQ(analyze_topology(mesh).genus, 0);
  EXPECT_EQ(mesh.surface.face_origin[3], 3);
}

TEST(Validation, StrictModeRefusesWhatItWouldRepair) {
  MeshBuildOptions strict;
  strict.validation.strict = true;
  RowMatrixX3i F(5, 3);
  F << tetra_faces(), 1, 1, 2;
  EXPECT_NE(error_of(tetra_vertices(), F, strict).find("face 4 (1, 1, 2) repeats a vertex"), std::string::npos);
  RowMatrixX3d V(5, 3);
  V << tetra_vertices(), 5, 5, 5;
  EXPECT_NE(error_of(V, tetra_faces(), strict).find("vertex 4 is not used by any face"), std::string::npos);
}

TEST(Validation, ZeroAreaAndUnreferencedAreWarnings) {
  RowMatrixX3d V(6, 3);
  V << tetra_vertices(), 2, 0, 0, 9, 9, 9;  // vertex 4 collinear with 0 and 1; vertex 5 unused
  RowMatrixX3i F(5, 3);
  F << tetra_faces(), 0, 1, 4;
  const Mesh mesh = build_mesh(V, F);
  const Finding* zero = find_kind(mesh.findings.warnings, "zero_area_face");
  const Finding* unused = find_kind(mesh.findings.warnings, "unreferenced_vertex");
  ASSERT_NE(zero, nullptr);
  ASSERT_NE(unused, nullptr);
  EXPECT_EQ(zero->example, 4);
  EXPECT_EQ(unused->example, 5);
  EXPECT_EQ(unused->count, 1);
}

TEST(Validation, TriangulationRejectsInconsistentSizes) {
  VectorXi loops(5), sizes(2);
  loops << 0, 1, 2, 3, 4;
  sizes << 3, 3;
  EXPECT_THROW(triangulate_polygons(loops, sizes), std::invalid_argument);
}

TEST(Validation, ReaderErrorsNameTheFile) {
  try {
    read_polygons("/nonexistent/mesh.off");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/mesh.off"), std::string::npos);
  }
  EXPECT_THROW(read_polygons(mesh_path("MANIFEST.md")), std::invalid_argument);
}

}  // namespace
}  // namespace genusmap::test

namespace genusmap::test {
namespace {

std::string read_error(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  try {
    read_polygons(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Files that make OpenMesh's own readers loop, abort or exhaust memory are refused before OpenMesh sees them.
TEST(Reader, CorruptFilesAreRefusedWithAReason) {
  EXPECT_NE(read_error("big.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n").find("declares 2000000000"),
            std::string::npos);
  EXPECT_NE(read_error("short.off", "OFF\n300 100 0\n0 0 0\n").find("declares 300 vertices"), std::string::npos);
  EXPECT_NE(read_error("bin.off", "OFF BINARY\n").find("binary OFF is not supported"), std::string::npos);
  EXPECT_NE(read_error("bad.off", "OFF 0 0.14 0\n").find("not 'OFF #vertices"), std::string::npos);
  EXPECT_NE(read_error("bad.ply", "ply\nformat binary_little_endian 1.0\nobj_info x element 9\nend_header\n")
                .find("in the middle"),
            std::string::npos);
  EXPECT_NE(read_error("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n").find("no end_header"),
            std::string::npos);
  EXPECT_NE(read_error("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2257751\n").find("refers to vertex 2257751"),
            std::string::npos);
  EXPECT_NE(read_error("slash.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf /1 2 3\n").find("malformed"), std::string::npos);
  // non-finite coordinates: OpenMesh's OFF reader then returns uninitialised indices, its OBJ reader drops the vertex
  EXPECT_NE(read_error("nan.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\nnan 1 0\n3 0 1 2\n3 1 3 2\n")
                .find("vertex 3 has the coordinate 'nan'"),
            std::string::npos);
  EXPECT_NE(read_error("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 inf 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n")
                .find("line 3: vertex 2 has the coordinate 'inf'"),
            std::string::npos);
}

TEST(Reader, OffCountsOnTheHeaderLineAreRead) {
  const std::string path = ::testing::TempDir() + "/inline.off";
  {
    std::ofstream out(path, std::ios::binary);
    out << "OFF 4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  }
  const PolygonSoup soup = read_polygons(path);
  EXPECT_EQ(soup.positions.rows(), 4);
  EXPECT_EQ(soup.polygon_sizes.size(), 4);
}

// The library checks a triangle-to-polygon map itself (the Python layer checks it too): one polygon index per
// triangle, each >= 0 (the user's numbering: a subset of an object's polygons keeps their indices), and for unwrap
// with room after them for its own labels of filled holes.
TEST(Validation, TrianglePolygonMapIsCheckedByTheLibrary) {
  const Mesh mesh = build_mesh(tetra_vertices(), tetra_faces());
  auto message = [&](const VectorXi& tri_polygon) {
    try {
      analyze_topology(mesh, &tri_polygon);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message((VectorXi(4) << 0, 0, 1, 1).finished()), "accepted");
  EXPECT_EQ(message((VectorXi(4) << 7, 7, 1000, 3).finished()), "accepted");
  EXPECT_EQ(message((VectorXi(3) << 0, 1, 2).finished()),
            "the triangle-to-polygon map has 3 entries but the mesh has 4 triangles");
  EXPECT_NE(message((VectorXi(4) << 0, -1, 2, 3).finished()).find("triangle 1 polygon -1"), std::string::npos);
  const VectorXi largest = (VectorXi(4) << 0, 1, 2, std::numeric_limits<int>::max()).finished();
  try {
    unwrap(mesh, tetra_faces(), UnwrapOptions{}, nullptr, &largest);
    ADD_FAILURE() << "unwrap took a polygon index that leaves no room for its own";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 3 polygon 2147483647"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace genusmap::test
