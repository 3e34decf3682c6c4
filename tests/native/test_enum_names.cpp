// The enum name tables (common/enum_names.h) of every option and result enum, and a cut renumbered to the input's
// vertices (to_input_numbering).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/cut/cut_handles.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/uv/boundary_map.h"
#include "genusmap/uv/fixed_boundary_map.h"
#include "genusmap/uv/unwrap.h"

namespace genusmap {

// A table in the wrong order and one with a repeated name: the compile-time check refuses both.
enum class Misordered { a, b };
template <>
struct EnumNames<Misordered> {
  static constexpr const char* option = "misordered";
  static constexpr std::array<EnumName<Misordered>, 2> names{{{Misordered::b, "b"}, {Misordered::a, "a"}}};
};
enum class Repeated { a, b };
template <>
struct EnumNames<Repeated> {
  static constexpr const char* option = "repeated";
  static constexpr std::array<EnumName<Repeated>, 2> names{{{Repeated::a, "a"}, {Repeated::b, "a"}}};
};
static_assert(!detail::table_is_ordered<Misordered>());
static_assert(!detail::table_is_ordered<Repeated>());
static_assert(detail::table_is_ordered<UnwrapMethod>());
static_assert(!has_enum_names_v<int>);

namespace {

// Every value of E round-trips through its name and back; the names are the expected ones in the enum's order.
template <class E>
void expect_round_trip(const std::vector<std::string>& expected) {
  EXPECT_EQ(enum_names<E>(), expected);
  for (size_t i = 0; i < expected.size(); ++i) {
    const E value = static_cast<E>(i);
    EXPECT_EQ(to_string(value), expected[i]);
    EXPECT_EQ(from_string<E>(expected[i]), value);
  }
}

TEST(EnumNames, EveryOptionAndResultEnumRoundTrips) {
  expect_round_trip<UnwrapMethod>({"auto", "tutte", "mvc", "harmonic", "conformal", "bff"});
  expect_round_trip<LoopStyle>({"lee", "paragraph"});
  expect_round_trip<JoinMethod>({"geodesic", "parameter"});
  expect_round_trip<CutMethod>({"reeb", "reeb+tree-cotree", "tree-cotree", "already-disk", "single-cut", "skipped"});
  expect_round_trip<LoopKind>({"handle", "tunnel", "unknown"});
  expect_round_trip<BoundaryShape>({"circle", "square"});
  expect_round_trip<BoundarySpacing>({"arc_length", "uniform"});
  expect_round_trip<InteriorWeights>({"uniform", "mean_value", "cotan"});
}

TEST(EnumNames, AWrongNameNamesTheOptionAndListsTheNames) {
  try {
    from_string<UnwrapMethod>("lscm");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "method must be 'auto', 'tutte', 'mvc', 'harmonic', 'conformal' or 'bff', got 'lscm'");
  }
  try {
    from_string<LoopStyle>("LEE");  // names are case-sensitive
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "mode must be 'lee' or 'paragraph', got 'LEE'");
  }
  EXPECT_THROW(from_string<BoundaryShape>(""), std::invalid_argument);
  EXPECT_THROW(to_string(static_cast<BoundarySpacing>(7)), std::invalid_argument);
}

TEST(CutNumbering, SeamsAndLoopsGoToTheInputVerticesTheMeshCameFrom) {
  // two triangles given as a soup of six vertices; welding leaves four Mesh vertices
  RowMatrixX3d V(6, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  RowMatrixX3i F(2, 3);
  F << 0, 1, 2, 3, 4, 5;
  MeshBuildOptions build;
  build.weld = true;
  const Mesh mesh = build_mesh(V, F, build);
  ASSERT_EQ(mesh.vertex_count(), 4);
  CutResult cut;
  cut.seams = {{0, 1}, {2, 3}};
  cut.loops.push_back({{0, 1, 2, 3}, LoopKind::handle, 2.5, 0, true});
  cut.seam_length = 2.0;
  const CutResult input = to_input_numbering(cut, mesh);
  const VectorXi& origin = mesh.surface.vertex_origin;
  ASSERT_EQ(input.seams.size(), 2u);
  for (size_t s = 0; s < 2; ++s)
    for (int k = 0; k < 2; ++k) {
      const int v = input.seams[s][k];
      EXPECT_EQ(v, origin[cut.seams[s][k]]);
      const Eigen::RowVector3d place = mesh.frame.centre + mesh.positions.row(cut.seams[s][k]) * mesh.frame.scale();
      EXPECT_LT((V.row(v) - place).norm(), 1e-12) << "the input vertex is at the Mesh vertex's place";
    }
  for (size_t i = 0; i < 4; ++i) EXPECT_EQ(input.loops[0].vertices[i], origin[cut.loops[0].vertices[i]]);
  EXPECT_EQ(input.loops[0].kind, LoopKind::handle);
  EXPECT_EQ(input.loops[0].length, 2.5);
  EXPECT_EQ(input.seam_length, 2.0);

  cut.seams.push_back({3, 4});  // vertex 4 is not a Mesh vertex
  try {
    to_input_numbering(cut, mesh);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "seam vertex 4 is not a vertex of the mesh (4 vertices)");
  }
}

}  // namespace
}  // namespace genusmap
