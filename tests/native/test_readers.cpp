// The mesh file readers, per format: coordinates exact in double precision, every malformed file refused with a
// message that names the file and the line or element, nothing dropped, nothing read from outside the file.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace genusmap::test {
namespace {

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/readers-" + name; }

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = temp_path(name);
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  return path;
}

// The message read_polygons refuses the file with, or "" if it reads it.
std::string error_of(const std::string& name, const std::string& bytes) {
  const std::string path = write_file(name, bytes);
  try {
    read_polygons(path);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// A mesh as text: coordinates exactly as written in the file, faces as 0-based indices.
struct TextMesh {
  std::vector<std::vector<std::string>> vertices;
  std::vector<std::vector<int>> faces;
};

const TextMesh tetra = {{{"0", "0", "0"}, {"1", "0", "0"}, {"0", "1", "0"}, {"0", "0", "1"}},
                        {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};

// The text formats genusmap reads, each written from a TextMesh.
enum class Text { obj, off, ply, stl };
const Text text_formats[] = {Text::obj, Text::off, Text::ply, Text::stl};

std::string extension(Text f) {
  switch (f) {
    case Text::obj:
      return ".obj";
    case Text::off:
      return ".off";
    case Text::ply:
      return ".ply";
    case Text::stl:
      return ".stl";
  }
  return "";
}

std::string write_text(Text format, const TextMesh& m) {
  std::ostringstream s;
  auto coords = [&](const std::vector<std::string>& v) { return v[0] + " " + v[1] + " " + v[2]; };
  switch (format) {
    case Text::obj:
      for (const auto& v : m.vertices) s << "v " << coords(v) << "\n";
      for (const auto& f : m.faces) {
        s << "f";
        for (int i : f) s << " " << i + 1;
        s << "\n";
      }
      break;
    case Text::off:
      s << "OFF\n" << m.vertices.size() << " " << m.faces.size() << " 0\n";
      for (const auto& v : m.vertices) s << coords(v) << "\n";
      for (const auto& f : m.faces) {
        s << f.size();
        for (int i : f) s << " " << i;
        s << "\n";
      }
      break;
    case Text::ply:
      s << "ply\nformat ascii 1.0\nelement vertex " << m.vertices.size()
        << "\nproperty double x\nproperty double y\nproperty double z\nelement face " << m.faces.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
      for (const auto& v : m.vertices) s << coords(v) << "\n";
      for (const auto& f : m.faces) {
        s << f.size();
        for (int i : f) s << " " << i;
        s << "\n";
      }
      break;
    case Text::stl:
      s << "solid test\n";
      for (const auto& f : m.faces) {
        s << "  facet normal 0 0 0\n    outer loop\n";
        for (int i : f) s << "      vertex " << coords(m.vertices[static_cast<std::size_t>(i)]) << "\n";
        s << "    endloop\n  endfacet\n";
      }
      s << "endsolid test\n";
      break;
  }
  return s.str();
}

PolygonSoup read_text(Text format, const TextMesh& m, const std::string& name) {
  return read_polygons(write_file(name + extension(format), write_text(format, m)));
}

// The vertex of `soup` at `position` (STL renumbers its welded corners in the order met).
long soup_vertex(const PolygonSoup& soup, double x, double y, double z) {
  for (Eigen::Index v = 0; v < soup.positions.rows(); ++v)
    if (soup.positions(v, 0) == x && soup.positions(v, 1) == y && soup.positions(v, 2) == z) return v;
  return -1;
}

// Checks that `soup` holds m's faces with m's coordinates, parsed exactly with strtod (the nearest double).
void expect_exact(const PolygonSoup& soup, const TextMesh& m, const std::string& what) {
  ASSERT_EQ(soup.positions.rows(), static_cast<Eigen::Index>(m.vertices.size())) << what;
  ASSERT_EQ(soup.polygon_sizes.size(), static_cast<Eigen::Index>(m.faces.size())) << what;
  Eigen::Index corner = 0;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    ASSERT_EQ(soup.polygon_sizes[static_cast<Eigen::Index>(f)], static_cast<int>(m.faces[f].size())) << what;
    for (int i : m.faces[f]) {
      const auto& v = m.vertices[static_cast<std::size_t>(i)];
      const double x = std::strtod(v[0].c_str(), nullptr), y = std::strtod(v[1].c_str(), nullptr),
                   z = std::strtod(v[2].c_str(), nullptr);
      const int read = soup.loop_vertices[corner++];
      EXPECT_EQ(soup.positions(read, 0), x) << what << " vertex " << i;
      EXPECT_EQ(soup.positions(read, 1), y) << what << " vertex " << i;
      EXPECT_EQ(soup.positions(read, 2), z) << what << " vertex " << i;
    }
  }
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Readers, EveryTextFormatReadsCoordinatesAsExactDoubles) {
  TextMesh m = tetra;
  m.vertices[0] = {"0.12345678901234567", "-1e39", "1e299"};   // beyond float32, near the top of double
  m.vertices[1] = {"1000000.1000000001", "2.5e-310", "-0.1"};  // a subnormal double
  m.vertices[2] = {"+3.0000000000000004", "1E-5", "179769313486231570e290"};
  for (Text f : text_formats) {
    const PolygonSoup soup = read_text(f, m, "exact");
    expect_exact(soup, m, extension(f));
    EXPECT_EQ(soup_vertex(soup, 0.12345678901234567, -1e39, 1e299) >= 0, true) << extension(f);
  }
}

TEST(Readers, HugeCoordinatesKeepEveryVertexAndFace) {
  // the OFF of the report, and an OBJ whose first vertex is beyond float32: nothing dropped, indices unchanged
  const std::string h = "OFF\n3 1 0\n1e39 0 0\n0 1e39 0\n0 0 1\n3 0 1 2\n";
  const PolygonSoup off = read_polygons(write_file("h.off", h));
  ASSERT_EQ(off.positions.rows(), 3);
  ASSERT_EQ(off.loop_vertices.size(), 3);
  EXPECT_EQ(off.loop_vertices[0], 0);
  EXPECT_EQ(off.loop_vertices[1], 1);
  EXPECT_EQ(off.loop_vertices[2], 2);
  EXPECT_EQ(off.positions(0, 0), 1e39);
  EXPECT_EQ(off.positions(1, 1), 1e39);
  TextMesh m = tetra;
  m.vertices[0][0] = "1e39";
  m.vertices[3][2] = "-1e299";
  for (Text f : text_formats) expect_exact(read_text(f, m, "huge"), m, extension(f));
}

TEST(Readers, NonFiniteOrOutOfRangeCoordinatesAreRefusedWithVertexAndLine) {
  for (const std::string bad : {"nan", "inf", "-inf", "1e400", "0x1p3", "1.5.2", "NaN"}) {
    TextMesh m = tetra;
    m.vertices[2][1] = bad;
    const std::string why = bad == "1e400"                       ? "beyond the range of a double"
                            : (bad == "0x1p3" || bad == "1.5.2") ? "not a number"
                                                                 : "not a finite number";
    // the line of vertex 2: OBJ line 3, OFF line 5, PLY line 12; STL: vertex 2 is first used by facet 0, corner 1
    const std::pair<Text, std::string> expected[] = {
        {Text::obj, "line 3: vertex 2 has the coordinate '" + bad},
        {Text::off, "line 5: vertex 2 has the coordinate '" + bad},
        {Text::ply, "line 12: vertex 2 has the coordinate '" + bad},
        {Text::stl, "line 5: facet 0 corner 1 has the coordinate '" + bad}};
    for (const auto& [f, part] : expected) {
      const std::string e = error_of("bad" + extension(f), write_text(f, m));
      EXPECT_TRUE(has(e, part) && has(e, why) && has(e, "bad" + extension(f))) << bad << ": " << e;
    }
  }
}

// Binary PLY: the header, then the vertices (x y z of `Scalar`) and the triangles (uchar count, int indices).
template <class Scalar>
std::string binary_ply(const std::vector<std::array<Scalar, 3>>& vertices, const std::vector<std::array<int, 3>>& faces,
                       bool big_endian, const std::string& type) {
  std::string s = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment made by the reader tests\nelement vertex " + std::to_string(vertices.size()) +
                  "\nproperty " + type + " x\nproperty " + type + " y\nproperty " + type + " z\nelement face " +
                  std::to_string(faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, std::size_t n) {
    const char* c = static_cast<const char*>(p);
    std::string bytes(c, n);
    if (big_endian) bytes.assign(bytes.rbegin(), bytes.rend());  // the test machine is little-endian
    s += bytes;
  };
  for (const auto& v : vertices)
    for (Scalar x : v) put(&x, sizeof(x));
  for (const auto& f : faces) {
    s += static_cast<char>(3);
    for (int i : f) put(&i, sizeof(i));
  }
  return s;
}

const std::vector<std::array<int, 3>> tetra_faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};

TEST(Readers, BinaryPlyReadsDoublesExactlyAndWidensFloats) {
  const std::vector<std::array<double, 3>> doubles = {
      {0.12345678901234567, 1e39, -1e299}, {1e6 + 0.1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<float, 3>> floats = {{0.1f, 3e38f, -1e-40f}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (bool big : {false, true}) {
    const PolygonSoup d = read_polygons(write_file("d.ply", binary_ply(doubles, tetra_faces, big, "double")));
    ASSERT_EQ(d.positions.rows(), 4);
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(d.positions(v, k), doubles[v][k]) << big;
    const PolygonSoup f = read_polygons(write_file("f.ply", binary_ply(floats, tetra_faces, big, "float")));
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(f.positions(v, k), static_cast<double>(floats[v][k])) << big;
    ASSERT_EQ(d.loop_vertices.size(), 12);
    for (int c = 0; c < 12; ++c) EXPECT_EQ(d.loop_vertices[c], tetra_faces[c / 3][c % 3]);
  }
}

TEST(Readers, BinaryPlyRefusesNonFiniteCoordinatesBadIndicesAndTruncation) {
  for (bool big : {false, true}) {
    std::vector<std::array<double, 3>> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    v[3][1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(has(error_of("nan.ply", binary_ply(v, tetra_faces, big, "double")),
                    "vertex 3 has a coordinate that is not a finite number"));
    v[3][1] = 0;
    std::vector<std::array<int, 3>> f = tetra_faces;
    f[2][1] = 4;
    EXPECT_TRUE(has(error_of("range.ply", binary_ply(v, f, big, "double")),
                    "face 2 uses vertex 4 but the file has 4 vertices"));
    f[2][1] = -1;
    EXPECT_TRUE(
        has(error_of("neg.ply", binary_ply(v, f, big, "double")), "face 2 uses vertex -1 but the file has 4 vertices"));
    const std::string whole = binary_ply(v, tetra_faces, big, "double");
    const std::string e = error_of("cut.ply", whole.substr(0, whole.size() - 5));
    EXPECT_TRUE(has(e, "the file ends inside face 3") && has(e, "cut.ply")) << e;
  }
}

TEST(Readers, TextFaceIndicesOutOfRangeOrNegativeAreRefusedWithTheFace) {
  for (int bad : {4, -1, 2147483647}) {
    TextMesh m = tetra;
    m.faces[1][2] = bad;
    const std::string off = error_of("range.off", write_text(Text::off, m));
    EXPECT_TRUE(has(off, "line 8: face 1 uses vertex " + std::to_string(bad) + " but the file has 4 vertices")) << off;
    const std::string ply = error_of("range.ply", write_text(Text::ply, m));
    EXPECT_TRUE(has(ply, "line 15: face 1 uses vertex " + std::to_string(bad) + " but the file has 4 vertices")) << ply;
  }
  // OBJ: 1-based, negative relative to the last vertex; 0 and beyond the count are refused
  EXPECT_TRUE(has(error_of("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
                  "line 4: face corner '4' refers to vertex 4 but only 3 are defined before it"));
  EXPECT_TRUE(has(error_of("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n"), "refers to vertex -4"));
  EXPECT_TRUE(has(error_of("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "refers to vertex 0"));
}

// Binary STL of `triangles` (each 9 floats), declaring `declared` triangles.
std::string binary_stl(const std::vector<std::array<float, 9>>& triangles, std::uint32_t declared) {
  std::string s(80, ' ');
  s.replace(0, 12, "binary test ");
  s.append(reinterpret_cast<const char*>(&declared), 4);
  for (const auto& t : triangles) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(t.data()), 36);
    s.append(2, '\0');
  }
  return s;
}

const std::vector<std::array<float, 9>> two_triangles = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}};

TEST(Readers, BinaryStlWeldsEqualCornersAndWidensFloatsExactly) {
  std::vector<std::array<float, 9>> t = two_triangles;
  t[0][0] = 0.1f;
  t[0][1] = -0.0f;  // equals +0: still one point with the other corners at 0
  const PolygonSoup soup = read_polygons(write_file("two.stl", binary_stl(t, 2)));
  ASSERT_EQ(soup.positions.rows(), 4);
  ASSERT_EQ(soup.polygon_sizes.size(), 2);
  EXPECT_EQ(soup.positions(0, 0), static_cast<double>(0.1f));
  EXPECT_EQ(soup.loop_vertices[1], soup.loop_vertices[3]);  // (1,0,0) shared
  EXPECT_EQ(soup.loop_vertices[2], soup.loop_vertices[5]);  // (0,1,0) shared
}

TEST(Readers, BinaryStlCountsThatDisagreeWithTheSizeEachHaveTheirOwnMessage) {
  const std::string good = binary_stl(two_triangles, 2);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {binary_stl(two_triangles, 0), "declares 0 triangles"},
      {binary_stl(two_triangles, 3), "declares 3 triangles (234 bytes) but the file has 184 bytes: it holds only 2"},
      {binary_stl(two_triangles, 1),
       "declares 1 triangles (134 bytes) but the file has 184 bytes: it holds 2 "
       "triangles, more than declared"},
      {binary_stl(two_triangles, 0xffffffffu), "4294967295, the largest count there is"},
      {good + "xyz", "declares 2 triangles (184 bytes) but the file has 187 bytes: 3 bytes follow the last triangle"},
      {good.substr(0, good.size() - 7), "it ends inside triangle 1 (truncated?)"},
      {good.substr(0, 50), "needs 84 bytes for its header and triangle count; the file has 50"},
  };
  std::vector<std::string> seen;
  for (const auto& [bytes, part] : cases) {
    const std::string e = error_of("count.stl", bytes);
    EXPECT_TRUE(has(e, part) && has(e, "count.stl")) << e;
    for (const std::string& other : seen) EXPECT_NE(e, other);
    seen.push_back(e);
  }
  std::vector<std::array<float, 9>> t = two_triangles;
  t[1][4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(has(error_of("nan.stl", binary_stl(t, 2)),
                  "triangle 1 (byte 134) has a corner coordinate that is not a finite number (nan)"));
  t[1][4] = std::numeric_limits<float>::infinity();
  EXPECT_TRUE(has(error_of("inf.stl", binary_stl(t, 2)), "not a finite number (inf)"));
}

TEST(Readers, AsciiStlMustBeWholeTriangles) {
  const std::string good = write_text(Text::stl, tetra);
  EXPECT_TRUE(has(error_of("cut.stl", good.substr(0, good.find("endsolid"))),
                  "the file ends after 4 facets without 'endsolid' (truncated?)"));
  EXPECT_TRUE(has(error_of("cut.stl", good.substr(0, good.rfind("endloop"))),
                  "the file ends inside facet 3 (line 23; truncated?)"));
  const std::string quad =
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
      "vertex 0 1 0\nendloop\nendfacet\nendsolid q\n";
  EXPECT_TRUE(has(error_of("quad.stl", quad), "line 7: facet 0 (line 2) has more than 3 vertices"));
  const std::string two =
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n"
      "endsolid q\n";
  EXPECT_TRUE(has(error_of("two.stl", two), "line 6: facet 0 (line 2) has 2 vertices"));
  EXPECT_TRUE(has(error_of("junk.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n"),
                  "line 4: facet 0 corner 0 has fewer than 3 coordinates"));
  EXPECT_TRUE(has(error_of("none.stl", "solid x\nendsolid x\n"), "it contains no facets"));
  // keywords in any case and several solids
  const PolygonSoup soup = read_polygons(
      write_file("caps.stl",
                 "SOLID a\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 0\nVERTEX 1 0 0\nVERTEX 0 1 0\nENDLOOP\n"
                 "ENDFACET\nENDSOLID a\nsolid b\r\nfacet normal 0 0 1\r\nouter loop\r\nvertex 1 0 0\r\n"
                 "vertex 1 1 0\r\nvertex 0 1 0\r\nendloop\r\nendfacet\r\nendsolid b\r\n"));
  EXPECT_EQ(soup.positions.rows(), 4);
  EXPECT_EQ(soup.polygon_sizes.size(), 2);
}

TEST(Readers, TruncatedOrLyingTextFilesAreRefused) {
  const std::string off = write_text(Text::off, tetra);
  EXPECT_TRUE(has(error_of("cut.off", off.substr(0, off.rfind("3 0 3 2"))),
                  "it declares 4 vertices and 4 faces but ends after 4 vertex lines and 3 face lines"));
  EXPECT_TRUE(has(error_of("cut.off", "OFF\n4 4 0\n0 0 0\n"), "ends after 1 vertex lines"));
  const std::string ply = write_text(Text::ply, tetra);
  EXPECT_TRUE(has(error_of("cut.ply", ply.substr(0, ply.rfind("3 0 3 2"))), "the file ends inside face 3"));
  EXPECT_TRUE(has(error_of("lie.ply",
                           "ply\nformat ascii 1.0\nelement vertex 1000\nproperty float x\nproperty float "
                           "y\nproperty float z\nend_header\n0 0 0\n1 0 0\n"),
                  "cannot fit in a file of"));
  EXPECT_TRUE(has(error_of("lie.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n5 0 1 2\n"),
                  "face 0 declares 5 vertices "
                  "but lists 3"));
}

TEST(Readers, EmptyCommentOnlyAndFacelessFilesAreRefused) {
  for (Text f : text_formats) EXPECT_TRUE(has(error_of("empty" + extension(f), ""), "the file is empty"));
  EXPECT_TRUE(has(error_of("comments.obj", "# nothing\n# here\n"), "it contains no vertices"));
  EXPECT_TRUE(has(error_of("points.obj", "v 0 0 0\nv 1 0 0\n"), "it contains no faces"));
  EXPECT_TRUE(has(error_of("comments.off", "# nothing\n\n# here\n"), "holds no OFF header"));
  EXPECT_TRUE(has(error_of("none.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "it contains no faces"));
  EXPECT_TRUE(has(error_of("comments.stl", "   \n"), "binary STL needs 84 bytes"));
  EXPECT_TRUE(has(error_of("none.ply",
                           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
                           "y\nproperty float z\nend_header\n0 0 0\n"),
                  "it contains no faces"));
}

TEST(Readers, DirectoriesAndMissingFilesAreNamed) {
  const std::string dir = temp_path("folder.obj");
  std::filesystem::create_directories(dir);
  try {
    read_polygons(dir);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "'" + dir + "' is a directory, not a mesh file")) << e.what();
  }
  try {
    read_polygons(temp_path("missing.off"));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(has(e.what(), "missing.off': no such file")) << e.what();
  }
}

TEST(Readers, ObjFeaturesArtistsFilesHold) {
  // 3D texture coordinates, v/vt/vn, v//vn, negative indices, a quad and a pentagon, CRLF, comments, groups,
  // materials, smoothing groups, vertex colours, a continued line
  const std::string obj =
      "# exported\r\nmtllib x.mtl\r\no thing\r\ng part\r\nv 0 0 0 1 0 0\r\nv 1 0 0\r\nv 1 1 0 # a comment\r\n"
      "v 0 1 0\r\nv 0.5 2 0\r\nvt 0 0 0\r\nvt 1 0 0\r\nvt 1 1 1\r\nvn 0 0 1\r\nusemtl red\r\ns 1\r\n"
      "f 1/1/1 2/2/1 3/3/1 4/1/1\r\nf -2//1 -3//1 \\\r\n -1//1\r\ns off\r\nf 1 2 5 3 4\r\nl 1 2\r\n";
  const PolygonSoup soup = read_polygons(write_file("features.obj", obj));
  ASSERT_EQ(soup.positions.rows(), 5);
  ASSERT_EQ(soup.polygon_sizes.size(), 3);
  EXPECT_EQ(soup.polygon_sizes[0], 4);
  EXPECT_EQ(soup.polygon_sizes[1], 3);
  EXPECT_EQ(soup.polygon_sizes[2], 5);
  const std::vector<int> loops = {0, 1, 2, 3, 3, 2, 4, 0, 1, 4, 2, 3};
  ASSERT_EQ(soup.loop_vertices.size(), static_cast<Eigen::Index>(loops.size()));
  for (std::size_t c = 0; c < loops.size(); ++c) EXPECT_EQ(soup.loop_vertices[static_cast<Eigen::Index>(c)], loops[c]);
  EXPECT_EQ(soup.positions(4, 1), 2.0);
  // a texture coordinate that is not made of numbers does not matter; OpenMesh's own words never appear
  EXPECT_EQ(error_of("vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt\nvt a b\nf 1/1 2/2 3/1\n"), "");
  EXPECT_TRUE(has(error_of("corner.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2 3\n"),
                  "face corner '1/1' refers to texture coordinate 1 but only 0 are defined before it"));
  // a face continued over three lines
  const PolygonSoup continued =
      read_polygons(write_file("continued.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 3 \\\n 1 \\\n2\nv 1 1 1\n"));
  ASSERT_EQ(continued.loop_vertices.size(), 3);
  EXPECT_EQ(continued.loop_vertices[0], 2);
  EXPECT_EQ(continued.loop_vertices[2], 1);
  EXPECT_EQ(continued.positions.rows(), 4);
  // a UTF-8 byte order mark does not hide the first vertex
  EXPECT_EQ(read_polygons(write_file("bom.obj", "\xEF\xBB\xBFv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).positions.rows(),
            3);
  EXPECT_TRUE(has(error_of("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n"), "line 3: a face needs at least three corners"));
  EXPECT_TRUE(has(error_of("short.obj", "v 0 0\n"), "line 1: vertex 0 has 2 coordinates, not 3"));
}

TEST(Readers, OffVariantsAndPlyExtrasAreRead) {
  const std::string coff =
      "# made by hand\nCOFF 4 4 6\n\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255 # red\n0 1 0 0 0 0 "
      "255\n# between\n0 0 1 0 0 0 255\n3 0 2 1 0.5 0.5 0.5\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  TextMesh m = tetra;
  expect_exact(read_polygons(write_file("c.off", coff)), m, "COFF");
  EXPECT_TRUE(has(error_of("4d.off", "4OFF\n1 1 0\n0 0 0 1\n"), "not supported"));
  // normals, colours, an extra face property and an extra element are skipped, in ascii and binary alike
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float nx\nproperty double x\nproperty "
      "double y\nproperty double z\nproperty uchar red\nelement face 4\nproperty uchar flags\n"
      "property list uchar int vertex_indices\nelement edge 1\nproperty int vertex1\nproperty int "
      "vertex2\nend_header\nnan 0 0 0 255\n0 1 0 0 255\n0 0 1 0 255\n0 0 0 1 255\n7 3 0 2 1\n7 3 "
      "0 1 3\n7 3 1 2 3\n7 3 0 3 2\n0 1\n";
  expect_exact(read_polygons(write_file("extra.ply", ply)), m, "PLY with extras");
  EXPECT_TRUE(has(error_of("more.ply",
                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                           "y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                           "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255\n"),
                  "line 13: face 0 holds more values than the header declares for it"));
  EXPECT_TRUE(has(error_of("strips.ply",
                           "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float "
                           "y\nproperty float z\nelement tristrips 1\nproperty list int int "
                           "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                  "triangle strips"));
}

// eight.off moved by 1e6: every coordinate must be the nearest double to the translated value written in the file.
TEST(Readers, SharedMeshTranslatedByAMillionKeepsItsExactCoordinates) {
  const PolygonSoup original = read_polygons(mesh_path("eight.off"));
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << original.positions.rows() << " " << original.polygon_sizes.size() << " 0\n";
  for (Eigen::Index v = 0; v < original.positions.rows(); ++v)
    s << original.positions(v, 0) + 1e6 << " " << original.positions(v, 1) + 1e6 << " "
      << original.positions(v, 2) + 1e6 << "\n";
  Eigen::Index corner = 0;
  for (Eigen::Index f = 0; f < original.polygon_sizes.size(); ++f) {
    s << original.polygon_sizes[f];
    for (int k = 0; k < original.polygon_sizes[f]; ++k) s << " " << original.loop_vertices[corner++];
    s << "\n";
  }
  const PolygonSoup moved = read_polygons(write_file("eight-moved.off", s.str()));
  ASSERT_EQ(moved.positions.rows(), original.positions.rows());
  for (Eigen::Index v = 0; v < original.positions.rows(); ++v)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(moved.positions(v, k), original.positions(v, k) + 1e6) << v;
  EXPECT_EQ(moved.loop_vertices, original.loop_vertices);
  // and the translated mesh has no zero-area face, as the original has none
  const Triangulation t = triangulate_polygons(moved.loop_vertices, moved.polygon_sizes);
  const Mesh mesh = build_mesh(moved.positions, t.faces);
  EXPECT_EQ(mesh.face_count(), 634);
  EXPECT_EQ(find_kind(mesh.findings.warnings, "zero_area_face"), nullptr);
}

}  // namespace
}  // namespace genusmap::test
