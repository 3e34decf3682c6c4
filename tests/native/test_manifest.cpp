// Topology of every mesh in ../shared/meshes against MANIFEST.md, per component.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <tuple>
#include <vector>

#include "test_support.h"

namespace genusmap::test {
namespace {

struct ExpectedComponent {
  bool orientable;
  int genus_or_crosscaps;
  int boundary_loops;
  bool operator<(const ExpectedComponent& o) const {
    return std::tie(orientable, genus_or_crosscaps, boundary_loops) <
           std::tie(o.orientable, o.genus_or_crosscaps, o.boundary_loops);
  }
  bool operator==(const ExpectedComponent& o) const { return !(*this < o) && !(o < *this); }
};

struct ManifestRow {
  const char* file;
  int V, E, F;  // as in MANIFEST.md: polygon counts (E over polygon edges)
  std::vector<ExpectedComponent> components;
};

void PrintTo(const ManifestRow& row, std::ostream* os) { *os << row.file; }

const std::vector<ManifestRow>& manifest() {
  static const std::vector<ManifestRow> rows = {
      {"moebius.obj", 280, 504, 224, {{false, 1, 1}}},
      {"bob_small.ply", 250, 750, 500, {{true, 1, 0}}},
      {"eight.off", 315, 951, 634, {{true, 2, 0}}},
      {"couplingdown.off", 1841, 5571, 3714, {{true, 9, 0}}},
      {"elephant-with-holes.off", 2798, 7371, 4463, {{true, 3, 106}}},
      {"spot.obj", 2930, 8784, 5856, {{true, 0, 0}}},
      {"3holes.off", 3596, 10800, 7200, {{true, 3, 0}}},
      {"holes.off", 4291, 12584, 8288, {{true, 0, 7}}},
      {"fertility.off", 4494, 13500, 9000, {{true, 4, 0}}},
      {"knot2.off", 5760, 17280, 11520, {{true, 1, 0}, {true, 1, 0}}},
      {"rocker-arm.obj", 10044, 30132, 20088, {{true, 1, 0}}},
      {"camelhead.off", 11381, 34084, 22704, {{true, 0, 1}}},
      {"double-torus-3-holes.off", 228, -1, 201, {{true, 2, 3}}},
      {"suzanne.obj", 507, -1, 500, {{true, 0, 1}, {true, 0, 1}, {true, 0, 2}}},
  };
  return rows;
}

class Manifest : public ::testing::TestWithParam<ManifestRow> {};

TEST_P(Manifest, TopologyPerComponentMatches) {
  const ManifestRow& row = GetParam();
  const Analysed a = analyse_file(row.file);
  const TopologyReport& t = a.topology;

  std::vector<ExpectedComponent> got;
  for (const ComponentTopology& c : t.components) {
    got.push_back({c.orientable, c.orientable ? c.genus : c.crosscaps, c.boundary_loops()});
    // the classification formula holds per component
    EXPECT_EQ(c.euler_characteristic, c.vertices - c.edges + c.faces);
    EXPECT_EQ(2 - c.euler_characteristic - c.boundary_loops(), c.orientable ? 2 * c.genus : c.crosscaps);
  }
  std::vector<ExpectedComponent> want = row.components;
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);

  // counts: the user's polygons and vertices; edges over polygons = triangle edges minus fan diagonals
  EXPECT_EQ(t.vertices, row.V);
  EXPECT_EQ(t.polygons, row.F);
  if (row.E >= 0) EXPECT_EQ(t.edges - (t.faces - t.polygons), row.E);
  EXPECT_EQ(t.orientable, std::all_of(want.begin(), want.end(), [](auto& c) { return c.orientable; }));

  // a clean file needs no repair
  if (std::string(row.file) != "moebius.obj") {
    EXPECT_TRUE(a.mesh.findings.repairs.empty()) << a.mesh.findings.repairs.front().message;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, Manifest, ::testing::ValuesIn(manifest()),
                         [](const ::testing::TestParamInfo<ManifestRow>& info) {
                           std::string name = info.param.file;
                           std::replace_if(
                               name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
                           return name;
                         });

TEST(Manifest, BoundaryLoopsAreClosedCyclesOfBoundaryEdges) {
  const Analysed a = analyse_file("elephant-with-holes.off");
  ASSERT_EQ(a.topology.boundary_loops, 106);
  // every loop's consecutive vertices are joined by an edge with one face, and no vertex repeats across loops
  std::map<std::pair<int, int>, int> edge_faces;
  const auto& F = a.triangles.faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int i = 0; i < 3; ++i) {
      int u = F(f, i), v = F(f, (i + 1) % 3);
      ++edge_faces[{std::min(u, v), std::max(u, v)}];
    }
  std::set<int> seen;
  size_t boundary_edges = 0;
  for (const auto& loop : a.topology.components[0].boundary_loop_vertices) {
    ASSERT_GE(loop.size(), 3u);
    for (size_t k = 0; k < loop.size(); ++k) {
      const int u = loop[k], v = loop[(k + 1) % loop.size()];
      EXPECT_EQ((edge_faces[{std::min(u, v), std::max(u, v)}]), 1) << "loop edge " << u << "-" << v;
      EXPECT_TRUE(seen.insert(u).second) << "vertex " << u << " on two loops";
      ++boundary_edges;
    }
  }
  size_t expected = 0;
  for (const auto& [edge, count] : edge_faces) expected += count == 1;
  EXPECT_EQ(boundary_edges, expected);
}

TEST(Manifest, BoundaryLoopFollowsFaceOrientation) {
  // camelhead is a disk: walking its boundary loop, each step a->b is a directed edge of some face
  const Analysed a = analyse_file("camelhead.off");
  std::set<std::pair<int, int>> directed;
  const auto& F = a.triangles.faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int i = 0; i < 3; ++i) directed.insert({F(f, i), F(f, (i + 1) % 3)});
  const auto& loop = a.topology.components[0].boundary_loop_vertices.at(0);
  for (size_t k = 0; k < loop.size(); ++k)
    EXPECT_TRUE((directed.count({loop[k], loop[(k + 1) % loop.size()]}))) << "step " << k;
}

}  // namespace
}  // namespace genusmap::test
