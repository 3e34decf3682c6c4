// Cut Handles on every shared mesh and on generated plates with 1 to 5 holes: each component opens into one verified
// disk, the Reeb path cuts exactly g non-separating loops, and every seam is an edge of the input mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include "genusmap/cut/cut_handles.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/cut/tree_cotree.h"
#include "genusmap/mesh/component_submesh.h"
#include "genusmap/topology/graph_components.h"
#include "test_support.h"

namespace genusmap::test {
namespace {

// The surface of a slab of voxels (2k+1) x 3 x 1 cells, each cell res^3 voxels, with k holes through it: a closed
// surface of genus k. Quads split into two triangles.
std::pair<RowMatrixX3d, RowMatrixX3i> holed_plate(int holes, int res) {
  const int nx = (2 * holes + 1) * res, ny = 3 * res, nz = res;
  std::set<Cell> cells;
  for (int x = 0; x < nx; ++x)
    for (int y = 0; y < ny; ++y)
      for (int z = 0; z < nz; ++z)
        if (!(y / res == 1 && (x / res) % 2 == 1)) cells.insert({x, y, z});
  return voxel_surface(cells);
}

// Independent of the cut code's own verification: cut the whole mesh along the seams and analyse the result.
void expect_cut_is_disks(const Mesh& mesh, const CutResult& cut, const TopologyReport& topology) {
  const SurfaceGraph graph = build_surface_graph(mesh.positions, mesh.surface.faces);
  std::vector<char> seam(static_cast<size_t>(graph.edge_count()), 0);
  for (const auto& [a, b] : cut.seams) {
    const int e = find_edge(graph, a, b);
    ASSERT_GE(e, 0) << "seam " << a << "-" << b << " is not a mesh edge";
    EXPECT_FALSE(graph.is_boundary(e)) << "seam on a boundary edge";
    seam[e] = 1;
  }
  const CutMesh open = cut_open(mesh.positions, mesh.surface.faces, graph, seam);
  int orientable = 0;
  for (const auto& c : topology.components) orientable += c.orientable;
  ASSERT_EQ(open.topology.components.size(), topology.components.size()) << "the cut split a component";
  for (const auto& c : open.topology.components) {
    EXPECT_EQ(c.euler_characteristic, 1) << "component " << c.index;
    EXPECT_EQ(c.boundary_loops(), 1) << "component " << c.index;
  }
  EXPECT_EQ(static_cast<int>(cut.components.size()), static_cast<int>(topology.components.size()));
  EXPECT_EQ(orientable, static_cast<int>(topology.components.size()));
}

void expect_loops_non_separating(const Mesh& mesh, const CutResult& cut) {
  for (const CutLoop& loop : cut.loops) {
    const Submesh s = component_submesh(mesh, loop.component);
    const SurfaceGraph g = build_surface_graph(s.positions, s.faces);
    std::map<int, int> local;
    for (Eigen::Index v = 0; v < s.mesh_vertex.size(); ++v) local[s.mesh_vertex[v]] = static_cast<int>(v);
    std::vector<int> cycle;
    for (int v : loop.vertices) cycle.push_back(local.at(v));
    EXPECT_TRUE(keeps_connected(g, std::vector<char>(static_cast<size_t>(g.edge_count()), 0), cycle))
        << "a loop separates component " << loop.component;
    EXPECT_GT(loop.length, 0.0);
  }
}

struct CutCase {
  const char* file;
  bool expect_reeb;  // the Reeb path (not the fallback) is expected on every component with genus > 0
};

class CutShared : public ::testing::TestWithParam<std::tuple<CutCase, LoopStyle>> {};

TEST_P(CutShared, EveryComponentOpensIntoADisk) {
  const auto& [c, style] = GetParam();
  const Analysed a = analyse_file(c.file);
  CutOptions options;
  options.loop_style = style;
  const CutResult cut = cut_handles(a.mesh, options);
  expect_cut_is_disks(a.mesh, cut, a.topology);
  expect_loops_non_separating(a.mesh, cut);
  int loops = 0;
  for (const ComponentCut& cc : cut.components) {
    EXPECT_TRUE(cc.disk) << cc.reason;
    if (cc.method == CutMethod::reeb) EXPECT_EQ(cc.loops, cc.genus);
    if (cc.method == CutMethod::reeb_tree_cotree) EXPECT_LT(cc.loops, cc.genus);
    loops += cc.loops;
    if (c.expect_reeb && cc.genus > 0) EXPECT_EQ(cc.method, CutMethod::reeb) << cc.reason;
  }
  EXPECT_EQ(static_cast<int>(cut.loops.size()), loops);
  // seams exist exactly when some component was not already a disk
  const bool all_disks = std::all_of(a.topology.components.begin(), a.topology.components.end(),
                                     [](const auto& t) { return t.genus == 0 && t.boundary_loops() == 1; });
  EXPECT_EQ(cut.seam_length > 0.0, !all_disks);
  EXPECT_EQ(cut.seams.empty(), all_disks);
}

INSTANTIATE_TEST_SUITE_P(
    SharedMeshes, CutShared,
    ::testing::Combine(::testing::Values(CutCase{"bob_small.ply", true}, CutCase{"eight.off", true},
                                         CutCase{"couplingdown.off", true}, CutCase{"3holes.off", true},
                                         CutCase{"fertility.off", true}, CutCase{"knot2.off", true},
                                         CutCase{"rocker-arm.obj", true}, CutCase{"spot.obj", true},
                                         CutCase{"holes.off", true}, CutCase{"camelhead.off", true},
                                         CutCase{"double-torus-3-holes.off", true}, CutCase{"suzanne.obj", true},
                                         CutCase{"elephant-with-holes.off", false}),
                       ::testing::Values(LoopStyle::lee, LoopStyle::paragraph)),
    [](const auto& info) {
      std::string name = std::get<0>(info.param).file;
      for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return name + "_" + to_string(std::get<1>(info.param));
    });

TEST(GraphComponents, EulerCharacteristicAndLoopsFromTheEdgeGraph) {
  // two triangles of a square, a closed tetrahedron, and two triangles touching at one vertex
  RowMatrixX3d V(4, 3);
  V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 1;
  RowMatrixX3i square(2, 3), tetrahedron(4, 3), bowtie(2, 3);
  square << 0, 1, 2, 0, 2, 3;
  tetrahedron << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  GraphComponents c = graph_components(build_surface_graph(V, square));
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].euler_characteristic, 1);
  EXPECT_EQ(c.components[0].boundary_loops, 1);
  EXPECT_TRUE(c.one_disk());
  c = graph_components(build_surface_graph(V, tetrahedron));
  ASSERT_EQ(c.components.size(), 1u);
  EXPECT_EQ(c.components[0].euler_characteristic, 2);
  EXPECT_EQ(c.components[0].boundary_loops, 0);
  EXPECT_FALSE(c.all_disks());
  RowMatrixX3d W(5, 3);
  W << 0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  bowtie << 0, 1, 2, 0, 3, 4;
  c = graph_components(build_surface_graph(W, bowtie));
  ASSERT_EQ(c.components.size(), 2u);
  EXPECT_TRUE(c.shared_vertex);
  EXPECT_TRUE(c.components[0].disk() && c.components[1].disk());  // each counts the shared vertex
  EXPECT_FALSE(c.all_disks());
  EXPECT_NE(c.face_component[0], c.face_component[1]);
  // a real mesh cut by cut_handles: one disk, as analyze_topology says
  const auto a = analyse_file("rocker-arm.obj");
  const CutResult cut = cut_handles(a.mesh);
  const SurfaceGraph g = build_surface_graph(a.mesh.positions, a.mesh.surface.faces);
  std::vector<char> seam(static_cast<size_t>(g.edge_count()), 0);
  for (const auto& [p, q] : cut.seams) seam[find_edge(g, p, q)] = 1;
  EXPECT_FALSE(graph_components(g).all_disks());  // genus 1 before the cut
  const CutMesh open = cut_open(a.mesh.positions, a.mesh.surface.faces, g, seam);
  EXPECT_TRUE(open.is_disk());
  EXPECT_TRUE(graph_components(build_surface_graph(open.positions, open.faces)).one_disk());
}

// cut_disk_count counts the cut without building it; it must say what building the cut and analysing it says, for
// disk cuts (Cut Handles', tree-cotree's, a genus-0 path), cuts into several disks (vertex stars cut out of a sphere)
// and everything else (too few seams, seams to spare, a stray edge, random walks, no seam, a star cut out of a disk),
// on a closed genus-1 part, a plate with holes and border, a closed genus-0 animal and a closed genus-3 part.
TEST(CutIsDisk, AgreesWithTheBuiltCutOnDiskAndNonDiskSeams) {
  std::mt19937 random(7);
  int disks = 0, several = 0, others = 0;
  for (const char* file : {"rocker-arm.obj", "holes.off", "spot.obj", "3holes.off"}) {
    SCOPED_TRACE(file);
    const Analysed a = analyse_file(file);
    const RowMatrixX3i& F = a.mesh.surface.faces;
    const SurfaceGraph g = build_surface_graph(a.mesh.positions, F);
    const int edges = g.edge_count();
    std::vector<std::vector<char>> trials;
    std::vector<char> handles(static_cast<size_t>(edges), 0);
    for (const auto& [p, q] : cut_handles(a.mesh).seams) {
      const int e = find_edge(g, p, q);
      ASSERT_GE(e, 0);
      handles[e] = 1;
    }
    trials.push_back(handles);
    std::vector<char> with_border = handles;  // the mesh's own boundary flagged too: already open, so no change
    for (int e = 0; e < edges; ++e) with_border[e] = with_border[e] || g.is_boundary(e);
    trials.push_back(with_border);
    std::vector<char> slit = handles;  // one interior edge away from every seam and boundary: a slit of one edge
    for (int e = 0; e < edges; ++e) {
      bool apart = !g.is_boundary(e) && !handles[e];
      for (int v : g.edge_vertices[e])
        for (int k = g.vertex_edge_start[v]; k < g.vertex_edge_start[v + 1] && apart; ++k)
          apart = !handles[g.vertex_edges[k]] && !g.is_boundary(g.vertex_edges[k]);
      if (apart) {
        slit[e] = 1;
        break;
      }
    }
    trials.push_back(slit);
    trials.push_back(tree_cotree_cut(g, std::vector<char>(static_cast<size_t>(edges), 0)));
    trials.emplace_back(static_cast<size_t>(edges), 0);
    for (int k = 0; k < 6; ++k) {
      std::vector<char> fewer = handles, more = handles;
      std::vector<int> seams;
      for (int e = 0; e < edges; ++e)
        if (handles[e]) seams.push_back(e);
      if (!seams.empty()) fewer[seams[random() % seams.size()]] = 0;
      more[random() % edges] = 1;
      trials.push_back(fewer);
      trials.push_back(more);
    }
    for (int walk = 0; walk < 8; ++walk) {  // a random walk along edges, 1 to 400 steps
      std::vector<char> seam(static_cast<size_t>(edges), 0);
      int v = static_cast<int>(random() % g.vertex_count);
      const int steps = 1 + static_cast<int>(random() % 400);
      for (int s = 0; s < steps; ++s) {
        const int degree = g.vertex_edge_start[v + 1] - g.vertex_edge_start[v];
        const int e = g.vertex_edges[g.vertex_edge_start[v] + static_cast<int>(random() % degree)];
        seam[e] = 1;
        v = g.other_vertex(e, v);
      }
      trials.push_back(seam);
    }
    // the links of one or two vertex stars away from the handle seams: each star a piece of its own
    std::vector<char> one_star(static_cast<size_t>(edges), 0), two_stars = one_star, handles_and_star = handles;
    int stars = 0;
    std::vector<char> near(static_cast<size_t>(g.vertex_count), 0);
    for (int v = 0; v < g.vertex_count && stars < 2; ++v) {
      bool apart = !near[v];
      for (int k = g.vertex_edge_start[v]; k < g.vertex_edge_start[v + 1] && apart; ++k) {
        const int e = g.vertex_edges[k];
        apart = !g.is_boundary(e) && !handles[e] && !near[g.other_vertex(e, v)];
      }
      if (!apart) continue;
      for (int k = g.vertex_edge_start[v]; k < g.vertex_edge_start[v + 1]; ++k) {
        const int e = g.vertex_edges[k];
        near[g.other_vertex(e, v)] = near[v] = 1;
        for (int f : g.edge_faces[e])
          for (int side : g.face_edges[f])
            if (g.edge_vertices[side][0] != v && g.edge_vertices[side][1] != v) {
              if (stars == 0) one_star[side] = handles_and_star[side] = 1;
              two_stars[side] = 1;
            }
      }
      ++stars;
    }
    trials.push_back(one_star);
    trials.push_back(two_stars);
    trials.push_back(handles_and_star);
    for (const std::vector<char>& seam : trials) {
      const CutMesh cut = cut_open(a.mesh.positions, F, g, seam);
      const GraphComponents pieces = graph_components(build_surface_graph(cut.positions, cut.faces));
      const int built = pieces.all_disks() ? static_cast<int>(pieces.components.size()) : -1;
      EXPECT_EQ(cut_disk_count(F, g, seam), built);
      EXPECT_EQ(cut_is_disk(F, g, seam), cut.is_disk());
      (built == 1 ? disks : built > 1 ? several : others) += 1;
    }
  }
  EXPECT_GE(disks, 8);  // every answer was put to the test
  EXPECT_GE(several, 2);
  EXPECT_GE(others, 40);
}

TEST(CutGenerated, PlatesWithOneToFiveHoles) {
  for (int holes = 1; holes <= 5; ++holes) {
    SCOPED_TRACE("holes " + std::to_string(holes));
    const auto [V, F] = holed_plate(holes, 3);
    const Mesh mesh = build_mesh(V, F);
    const TopologyReport t = analyze_topology(mesh);
    ASSERT_EQ(t.genus, holes);
    ASSERT_TRUE(mesh.findings.repairs.empty());
    for (LoopStyle style : {LoopStyle::lee, LoopStyle::paragraph}) {
      CutOptions options;
      options.loop_style = style;
      const CutResult cut = cut_handles(mesh, options);
      expect_cut_is_disks(mesh, cut, t);
      expect_loops_non_separating(mesh, cut);
      ASSERT_EQ(cut.components.size(), 1u);
      EXPECT_EQ(cut.components[0].method, CutMethod::reeb) << cut.components[0].reason;
      EXPECT_EQ(cut.components[0].reeb_loops, holes);
      EXPECT_EQ(static_cast<int>(cut.loops.size()), holes);
    }
  }
}

// The field's elimination order comes back per mesh vertex: within a component with handles every vertex has a rank
// of its own (0 .. n-1, so a chart of it can order its systems by them), a genus-0 component solves no field.
TEST(CutGenerated, VertexRankOrdersEachComponentWithHandlesOnce) {
  const auto [P, Q] = holed_plate(3, 3);
  RowMatrixX3d S;
  RowMatrixX3i T;
  icosahedron_sphere(2, S, T);
  RowMatrixX3d V(P.rows() + S.rows(), 3);
  RowMatrixX3i F(Q.rows() + T.rows(), 3);
  V << P, S.rowwise() + Eigen::RowVector3d(10.0, 0.0, 0.0);
  F << Q, T.array() + static_cast<int>(P.rows());
  const Mesh mesh = build_mesh(V, F);
  const CutResult cut = cut_handles(mesh);
  ASSERT_EQ(cut.vertex_rank.size(), static_cast<size_t>(mesh.vertex_count()));
  const Submesh plate = component_submesh(mesh, mesh.surface.face_component[0]);
  std::vector<int> ranks;
  for (Eigen::Index v = 0; v < plate.mesh_vertex.size(); ++v) ranks.push_back(cut.vertex_rank[plate.mesh_vertex[v]]);
  std::sort(ranks.begin(), ranks.end());
  for (size_t i = 0; i < ranks.size(); ++i) ASSERT_EQ(ranks[i], static_cast<int>(i));
  EXPECT_EQ(std::count(cut.vertex_rank.begin(), cut.vertex_rank.end(), -1), static_cast<std::ptrdiff_t>(S.rows()));
  EXPECT_TRUE(to_input_numbering(cut, mesh).vertex_rank.empty());
}

TEST(CutGenerated, HandlesOnlyLeavesAConnectedGenusZeroSurface) {
  const auto [V, F] = holed_plate(3, 3);
  const Mesh mesh = build_mesh(V, F);
  CutOptions options;
  options.handles_only = true;
  const CutResult cut = cut_handles(mesh, options);
  ASSERT_EQ(cut.loops.size(), 3u);
  const SurfaceGraph graph = build_surface_graph(mesh.positions, mesh.surface.faces);
  std::vector<char> seam(static_cast<size_t>(graph.edge_count()), 0);
  for (const auto& [a, b] : cut.seams) seam[find_edge(graph, a, b)] = 1;
  const CutMesh open = cut_open(mesh.positions, mesh.surface.faces, graph, seam);
  ASSERT_EQ(open.topology.components.size(), 1u);
  EXPECT_EQ(open.topology.components[0].genus, 0);
  EXPECT_EQ(open.topology.components[0].boundary_loops(), 6);  // two sides per handle loop
}

TEST(CutGenerated, TreeCotreeFallbackAlsoGivesADisk) {
  const Analysed a = analyse_file("3holes.off");
  CutOptions options;
  options.force_tree_cotree = true;
  const CutResult forced = cut_handles(a.mesh, options);
  expect_cut_is_disks(a.mesh, forced, a.topology);
  EXPECT_EQ(forced.components[0].method, CutMethod::tree_cotree);
  const CutResult reeb = cut_handles(a.mesh);
  EXPECT_LT(reeb.seam_length, forced.seam_length);  // the Reeb + min-cut seams are the shorter ones
}

TEST(CutGenerated, MoebiusIsSkippedWithAReason) {
  const Analysed a = analyse_file("moebius.obj");
  const CutResult cut = cut_handles(a.mesh);
  ASSERT_EQ(cut.components.size(), 1u);
  EXPECT_EQ(cut.components[0].method, CutMethod::skipped);
  EXPECT_NE(cut.components[0].reason.find("non-orientable"), std::string::npos);
  EXPECT_TRUE(cut.seams.empty());
  ASSERT_EQ(cut.findings.warnings.size(), 1u);
  EXPECT_EQ(cut.findings.warnings[0].kind, "component_skipped");
}

TEST(CutGenerated, SeamsAvoidPolygonDiagonals) {
  const Analysed a = analyse_file("double-torus-3-holes.off");
  VectorXi face_polygon(a.mesh.face_count());
  for (int f = 0; f < a.mesh.face_count(); ++f)
    face_polygon[f] = a.triangles.tri_polygon[a.mesh.surface.face_origin[f]];
  const CutResult cut = cut_handles(a.mesh, {}, &face_polygon);
  expect_cut_is_disks(a.mesh, cut, a.topology);
  // every seam is an edge of one of the file's polygons
  std::set<std::pair<int, int>> polygon_edges;
  int start = 0;
  for (Eigen::Index p = 0; p < a.soup.polygon_sizes.size(); ++p) {
    const int k = a.soup.polygon_sizes[p];
    for (int i = 0; i < k; ++i) {
      const int u = a.soup.loop_vertices[start + i], v = a.soup.loop_vertices[start + (i + 1) % k];
      polygon_edges.insert({std::min(u, v), std::max(u, v)});
    }
    start += k;
  }
  for (const auto& [a0, b0] : cut.seams) {
    const int u = a.mesh.surface.vertex_origin[a0], v = a.mesh.surface.vertex_origin[b0];
    EXPECT_TRUE(polygon_edges.count({std::min(u, v), std::max(u, v)})) << "seam on a diagonal " << u << "-" << v;
  }
}

}  // namespace
}  // namespace genusmap::test
