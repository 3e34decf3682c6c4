// Repairs on the broken real-world meshes of ../shared/meshes/messy and on small constructed cases: the result is
// a manifold, consistently oriented half-edge mesh and every repair is reported.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "mesh/halfedge_mesh.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

// The half-edge mesh is a 2-manifold: every vertex a single fan, and every edge with at most two faces.
void expect_manifold(const Mesh& mesh) {
  const OpenMeshTriMesh& om = mesh.halfedge->mesh;
  ASSERT_EQ(om.n_faces(), static_cast<size_t>(mesh.face_count()));
  for (const auto vh : om.vertices()) EXPECT_TRUE(om.is_manifold(vh)) << "vertex " << vh.idx();
  // every interior edge is run in opposite directions by its two faces (consistent orientation)
  std::map<std::pair<int, int>, int> directed;
  const auto& F = mesh.surface.faces;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int i = 0; i < 3; ++i) EXPECT_EQ((++directed[{F(f, i), F(f, (i + 1) % 3)}]), 1) << "face " << f;
}

TEST(Messy, BlobbyShuffledIsReorientedConsistently) {
  const Analysed a = analyse_file("messy/blobby-shuffled.off");
  ASSERT_EQ(a.topology.components.size(), 1u);
  EXPECT_EQ(a.topology.components[0].genus, 0);
  EXPECT_TRUE(a.topology.closed);
  const Finding* flip = find_kind(a.mesh.findings.repairs, "flipped_face");
  ASSERT_NE(flip, nullptr);
  EXPECT_GT(flip->count, 0);
  EXPECT_LT(flip->count, a.topology.faces / 2 + 1);  // the majority orientation is kept
  expect_manifold(a.mesh);
}

TEST(Messy, PigNonManifoldVerticesAreSplit) {
  const Analysed a = analyse_file("messy/pig.stl");
  const Finding* split = find_kind(a.mesh.findings.repairs, "nonmanifold_vertex");
  ASSERT_NE(split, nullptr);
  EXPECT_EQ(split->count, 421);  // MANIFEST.md: 0 non-manifold edges, 421 non-manifold vertices
  EXPECT_EQ(find_kind(a.mesh.findings.repairs, "nonmanifold_edge"), nullptr);
  EXPECT_GT(a.mesh.vertex_count(), static_cast<int>(a.soup.positions.rows()) - 1);
  expect_manifold(a.mesh);
}

TEST(Messy, PolygonMeshAndTeapot) {
  for (const auto& [name, nm_vertices] :
       std::vector<std::pair<std::string, int>>{{"messy/polygon_mesh.off", 2}, {"messy/teapot.obj", 38}}) {
    SCOPED_TRACE(name);
    const Analysed a = analyse_file(name);
    const Finding* split = find_kind(a.mesh.findings.repairs, "nonmanifold_vertex");
    ASSERT_NE(split, nullptr);
    EXPECT_EQ(split->count, nm_vertices);
    expect_manifold(a.mesh);
    for (const auto& c : a.topology.components) EXPECT_TRUE(c.orientable);
  }
}

TEST(Messy, MoebiusIsNonOrientableWithOneCrosscap) {
  const Analysed a = analyse_file("moebius.obj");
  ASSERT_EQ(a.topology.components.size(), 1u);
  const auto& c = a.topology.components[0];
  EXPECT_FALSE(c.orientable);
  EXPECT_EQ(c.crosscaps, 1);
  EXPECT_EQ(c.boundary_loops(), 1);
  const Finding* w = find_kind(a.mesh.findings.warnings, "non_orientable");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(a.mesh.surface.conflict_edges, 4);  // MANIFEST.md: 4 edges where orientations clash
  EXPECT_EQ(find_kind(a.mesh.findings.repairs, "flipped_face"), nullptr);  // the file's own orientation is kept
  expect_manifold(a.mesh);
}

// Every triangle of eight.off with its own three vertices, as an STL export stores it.
TEST(Weld, UnweldedSoupWeldsBackToTheDoubleTorus) {
  const Analysed a = analyse_file("eight.off");
  const auto& F = a.triangles.faces;
  RowMatrixX3d V(3 * F.rows(), 3);
  RowMatrixX3i S(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      V.row(3 * f + k) = a.soup.positions.row(F(f, k));
      S(f, k) = static_cast<int>(3 * f + k);
    }
  const TopologyReport loose = analyze_topology(build_mesh(V, S));
  EXPECT_EQ(loose.components.size(), static_cast<size_t>(F.rows()));  // every triangle its own disk

  MeshBuildOptions weld;
  weld.weld = true;
  const Mesh mesh = build_mesh(V, S, weld);
  const TopologyReport t = analyze_topology(mesh);
  ASSERT_EQ(t.components.size(), 1u);
  EXPECT_EQ(t.genus, 2);
  EXPECT_EQ(t.vertices, 315);
  const Finding* w = find_kind(mesh.findings.repairs, "welded_vertex");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->count, 3 * F.rows() - 315);
}

TEST(Constructed, ThreeFacesOnOneEdgeBecomeThreeDisks) {
  RowMatrixX3d V(5, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1;
  RowMatrixX3i F(3, 3);
  F << 0, 1, 2, 1, 0, 3, 0, 1, 4;  // edge (0,1) has three faces
  const Mesh mesh = build_mesh(V, F);
  const TopologyReport t = analyze_topology(mesh);
  ASSERT_NE(find_kind(mesh.findings.repairs, "nonmanifold_edge"), nullptr);
  ASSERT_EQ(t.components.size(), 3u);
  for (const auto& c : t.components) {
    EXPECT_EQ(c.genus, 0);
    EXPECT_EQ(c.boundary_loops(), 1);
    EXPECT_EQ(c.euler_characteristic, 1);
  }
  expect_manifold(mesh);
}

TEST(Constructed, TwoTetrahedraOnOneVertexSplitIntoTwoSpheres) {
  RowMatrixX3d V(7, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  RowMatrixX3i F(8, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2,  // tetrahedron 0,1,2,3
      0, 4, 5, 0, 5, 6, 0, 6, 4, 4, 6, 5;   // tetrahedron 0,4,5,6 sharing vertex 0
  const Mesh mesh = build_mesh(V, F);
  const TopologyReport t = analyze_topology(mesh);
  const Finding* split = find_kind(mesh.findings.repairs, "nonmanifold_vertex");
  ASSERT_NE(split, nullptr);
  EXPECT_EQ(split->count, 1);
  EXPECT_EQ(split->example, 0);
  ASSERT_EQ(t.components.size(), 2u);
  for (const auto& c : t.components) {
    EXPECT_EQ(c.genus, 0);
    EXPECT_TRUE(c.closed);
    EXPECT_EQ(c.euler_characteristic, 2);
  }
  expect_manifold(mesh);
}

TEST(Constructed, FlippedFaceInATetrahedronIsFlippedBack) {
  RowMatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  RowMatrixX3i F(4, 3);
  F << 0, 2, 1, 0, 1, 3, 1, 3, 2, 0, 3, 2;  // face 2 reversed
  const Mesh mesh = build_mesh(V, F);
  const Finding* flip = find_kind(mesh.findings.repairs, "flipped_face");
  ASSERT_NE(flip, nullptr);
  EXPECT_EQ(flip->count, 1);
  EXPECT_EQ(flip->example, 2);
  EXPECT_EQ(analyze_topology(mesh).genus, 0);
  expect_manifold(mesh);
}

}  // namespace
}  // namespace genusmap::test
