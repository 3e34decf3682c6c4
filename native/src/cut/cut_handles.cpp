#include "genusmap/cut/cut_handles.h"

#include <algorithm>
#include <stdexcept>

#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/boundary_linking.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/cut/parameter_linking.h"
#include "genusmap/cut/tree_cotree.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/mesh/component_submesh.h"
#include "genusmap/mesh/validate_mesh.h"
#include "genusmap/topology/analyze_topology.h"
#include "genusmap/topology/graph_components.h"

namespace genusmap {

namespace {

// The component cut along `seam` is one disk (handles_only: one genus-0 surface, chi + loops = 2). The disk test
// counts the cut's vertices, edges and faces; the genus-0 test reads the cut surface's edge graph.
bool verify(const Submesh& s, const SurfaceGraph& g, const std::vector<char>& seam, bool handles_only) {
  if (!handles_only) return cut_is_disk(s.faces, g, seam);
  const CutMesh cut = cut_open(s.positions, s.faces, g, seam, /*analyse=*/false);
  const GraphComponents c = graph_components(build_surface_graph(cut.positions, cut.faces));
  return !c.shared_vertex && c.components.size() == 1 &&
         c.components[0].euler_characteristic + c.components[0].boundary_loops == 2;
}

// One component while it is cut: its arrays, which edges may not be seams, and the cut so far.
struct ComponentWork {
  ComponentWork(const Mesh& m, const CutOptions& o) : mesh(m), options(o) {}
  ComponentWork(const ComponentWork&) = delete;  // graph_ may point into own_graph
  ComponentWork& operator=(const ComponentWork&) = delete;
  const Mesh& mesh;
  const CutOptions& options;
  Submesh s;
  SurfaceGraph own_graph;                // the component's graph, unless it is the mesh's
  const SurfaceGraph* graph_ = nullptr;  // own_graph or the mesh's
  const SurfaceGraph& graph() const { return *graph_; }
  std::vector<char> blocked;    // per edge: a triangulation diagonal (both faces from one user polygon)
  std::vector<double> weights;  // per edge: its length, kBlocked where blocked
  std::vector<char> seam;       // per edge: cut
  std::vector<CutLoop> loops;
  std::vector<int> field_rank;  // per submesh vertex: the handle loops' field elimination step (empty: no field)
  ComponentCut cc;
  bool done = false;  // a cut was made that is to be verified
};

// The submesh is the mesh itself, in its numbering.
bool whole_mesh(const Submesh& s, const Mesh& mesh) {
  if (s.mesh_vertex.size() != mesh.vertex_count() || s.mesh_face.size() != mesh.face_count()) return false;
  for (Eigen::Index v = 0; v < s.mesh_vertex.size(); ++v)
    if (s.mesh_vertex[v] != v) return false;
  for (Eigen::Index f = 0; f < s.mesh_face.size(); ++f)
    if (s.mesh_face[f] != f) return false;
  return true;
}

// Why the component cannot be cut (empty: it can): it is non-orientable, or has no area. Builds its arrays if it can
// (its graph: the mesh's, when it is the whole mesh and the caller has that).
std::string prepare(ComponentWork& w, const ComponentTopology& component, const VectorXi* face_polygon,
                    const SurfaceGraph* mesh_graph) {
  if (!component.orientable)
    return "non-orientable (" + std::to_string(component.crosscaps) +
           " crosscap(s)): it has no handles to cut and cannot be cut into an orientable disk chart";
  w.s = component_submesh(w.mesh, component.index);
  if (zero_area_surface(w.s.positions, w.s.faces))
    // no surface to cut (collinear or coincident vertices): no field, path or disk is defined on it
    return "it has zero area: its " + std::to_string(w.s.faces.rows()) + " face(s) (first: input face " +
           std::to_string(w.mesh.surface.face_origin[w.s.mesh_face[0]]) + ") have collinear or coincident vertices";
  if (mesh_graph && whole_mesh(w.s, w.mesh)) {
    w.graph_ = mesh_graph;
  } else {
    w.own_graph = build_surface_graph(w.s.positions, w.s.faces);
    w.graph_ = &w.own_graph;
  }
  const SurfaceGraph& g = w.graph();
  w.blocked.assign(static_cast<size_t>(g.edge_count()), 0);
  if (face_polygon)
    for (int e = 0; e < g.edge_count(); ++e) {
      const int f0 = g.edge_faces[e][0], f1 = g.edge_faces[e][1];
      w.blocked[e] = f0 >= 0 && f1 >= 0 && (*face_polygon)[w.s.mesh_face[f0]] == (*face_polygon)[w.s.mesh_face[f1]];
    }
  w.weights = g.edge_length;
  for (int e = 0; e < g.edge_count(); ++e)
    if (w.blocked[e]) w.weights[e] = kBlocked;
  w.seam.assign(static_cast<size_t>(g.edge_count()), 0);
  return {};
}

// Joins every boundary of the component cut along w.seam into one.
bool link(ComponentWork& w) {
  return w.options.join == JoinMethod::parameter
             ? link_boundaries_in_parameter_domain(w.s.positions, w.s.faces, w.graph(), w.seam, w.weights)
             : link_boundaries_geodesic(w.s.positions, w.s.faces, w.graph(), w.seam, w.weights);
}

// A closed genus-0 component opens into a disk along one path; the path between the two farthest vertices is where
// Lee's field has its source and sink.
void single_cut(ComponentWork& w) {
  const SurfaceGraph& g = w.graph();
  const auto ends = farthest_pair(g);
  const ShortestPaths sp = shortest_paths(g, {ends[0]}, w.weights);
  if (!(sp.distance[ends[1]] < kBlocked)) return;
  std::vector<int> path = sp.path_to_source(ends[1]);
  // A cut along one edge would leave a two-edge boundary (both copies of the edge join the same two vertices), which
  // is no triangle mesh: on small meshes, where the farthest vertices are neighbours, the path goes on over one more
  // edge (to the neighbour of its end farthest from its start).
  if (path.size() == 2) {
    int next = -1;
    double best = -1.0;
    for (int k = g.vertex_edge_start[path[1]]; k < g.vertex_edge_start[path[1] + 1]; ++k) {
      const int e = g.vertex_edges[k];
      const int v = g.other_vertex(e, path[1]);
      if (v == path[0] || w.blocked[e]) continue;
      const double d = (w.s.positions.row(v) - w.s.positions.row(path[0])).norm();
      if (d > best) best = d, next = v;
    }
    if (next >= 0) path.push_back(next);
  }
  if (path.size() >= 3)
    for (size_t i = 0; i + 1 < path.size(); ++i) w.seam[find_edge(g, path[i], path[i + 1])] = 1;
}

// Keeps the Reeb loops cut so far; the tree-cotree cut graph of the surface cut along them does the rest.
void complete_with_tree_cotree(ComponentWork& w) {
  const SurfaceGraph& g = w.graph();
  const CutMesh partial = cut_open(w.s.positions, w.s.faces, g, w.seam);
  const SurfaceGraph pg = build_surface_graph(partial.positions, partial.faces);
  std::vector<int> original(static_cast<size_t>(pg.edge_count()));
  std::vector<char> partial_blocked(static_cast<size_t>(pg.edge_count()), 0);
  for (int e = 0; e < pg.edge_count(); ++e) {
    original[e] =
        find_edge(g, partial.vertex_origin[pg.edge_vertices[e][0]], partial.vertex_origin[pg.edge_vertices[e][1]]);
    partial_blocked[e] = original[e] < 0 || w.blocked[original[e]];
  }
  const std::vector<char> rest = tree_cotree_cut(pg, partial_blocked);
  for (int e = 0; e < pg.edge_count(); ++e)
    if (rest[e] && original[e] >= 0) w.seam[original[e]] = 1;
  prune_dangling_seams(g, w.seam);
}

// Genus > 0 by the Reeb graph: the handle loops, then the boundaries linked into one (or, when some handle got no
// loop, the rest cut by tree-cotree).
void cut_reeb_loops(ComponentWork& w, const ComponentTopology& component, Findings& findings, Stopwatch& clock) {
  ComponentCut& cc = w.cc;
  HandleLoopOptions loop_options;
  loop_options.style = w.options.loop_style;
  loop_options.smoothing = w.options.smoothing;
  loop_options.smoothing_options = w.options.smoothing_options;
  loop_options.prefer_tunnels = w.options.prefer_tunnels;
  HandleLoops found = handle_loops(w.s.positions, w.s.faces, w.graph(), loop_options, w.blocked);
  add_timings(findings.timings, found.timings);
  clock.restart();
  w.field_rank = std::move(found.field_rank);
  cc.reeb_loops = found.reeb_loops;
  cc.critical_points = found.critical_points;
  cc.loops = static_cast<int>(found.loops.size());
  for (HandleLoop& h : found.loops) {
    if (h.source == LoopSource::cotree) ++cc.cotree_loops;
    CutLoop loop;
    for (int e : cycle_edges(w.graph(), h.vertices)) w.seam[e] = 1;
    loop.length = w.mesh.frame.length(cycle_length(w.s.positions, h.vertices));  // in input units
    loop.vertices = std::move(h.vertices);
    loop.kind = h.kind;
    loop.component = component.index;
    loop.smoothed = h.smoothed;
    w.loops.push_back(std::move(loop));
  }
  if (cc.loops < cc.genus) {
    cc.reason = "the Reeb graph (" + std::to_string(cc.reeb_loops) + " loops) gave " + std::to_string(cc.loops) +
                " of " + std::to_string(cc.genus) + " independent non-separating loops";
    if (cc.loops > 0 && !w.options.handles_only) {
      complete_with_tree_cotree(w);
      cc.method = CutMethod::reeb_tree_cotree;
      cc.reason += "; the remaining handles were cut by the tree-cotree cut graph";
      w.done = true;
      clock.lap("tree-cotree");
    }
    return;
  }
  cc.method = CutMethod::reeb;
  w.done = w.options.handles_only || link(w);
  if (!w.done) cc.reason = "linking the boundaries of the cut surface failed";
  if (w.done && !w.options.handles_only) prune_dangling_seams(w.graph(), w.seam);
  clock.lap("joining");
}

double seam_length(const SurfaceGraph& g, const std::vector<char>& seam) {
  double length = 0.0;
  for (int e = 0; e < g.edge_count(); ++e) length += seam[e] ? g.edge_length[e] : 0.0;
  return length;
}

// A partial Reeb cut completed by tree-cotree is kept only if it is shorter than the plain tree-cotree cut.
void prefer_shorter_tree_cotree(ComponentWork& w) {
  const std::vector<char> plain = tree_cotree_cut(w.graph(), w.blocked);
  if (seam_length(w.graph(), plain) < seam_length(w.graph(), w.seam) && verify(w.s, w.graph(), plain, false)) {
    w.seam = plain;
    w.loops.clear();
    w.cc.loops = 0;
    w.cc.cotree_loops = 0;
    w.cc.method = CutMethod::tree_cotree;
    w.cc.reason += ", but the plain tree-cotree cut graph is shorter and was used";
  }
}

// The component's seams and loops in Mesh numbering, and the warning its cut calls for.
void emit(ComponentWork& w, CutResult& result) {
  const SurfaceGraph& g = w.graph();
  for (int e = 0; e < g.edge_count(); ++e) {
    if (!w.seam[e]) continue;
    result.seams.push_back({w.s.mesh_vertex[g.edge_vertices[e][0]], w.s.mesh_vertex[g.edge_vertices[e][1]]});
    result.seam_length += w.mesh.frame.length(g.edge_length[e]);  // in input units
  }
  for (CutLoop& loop : w.loops) {
    for (int& v : loop.vertices) v = w.s.mesh_vertex[v];
    result.loops.push_back(std::move(loop));
  }
  if (!w.field_rank.empty()) {
    result.vertex_rank.resize(static_cast<size_t>(w.mesh.vertex_count()), -1);
    for (size_t v = 0; v < w.field_rank.size(); ++v) result.vertex_rank[w.s.mesh_vertex[v]] = w.field_rank[v];
  }
  const ComponentCut& cc = w.cc;
  if (!cc.disk)
    result.findings.warnings.push_back(
        {"cut_not_verified", 1, cc.index,
         "component " + std::to_string(cc.index) + " could not be cut into a verified disk: " + cc.reason});
  else if ((cc.method == CutMethod::tree_cotree || cc.method == CutMethod::reeb_tree_cotree) && !cc.reason.empty())
    result.findings.warnings.push_back(
        {"cut_fallback", 1, cc.index,
         "component " + std::to_string(cc.index) + " used the tree-cotree fallback: " + cc.reason});
}

// Cuts one orientable component with an area: the cut its topology calls for, verified, with the tree-cotree cut
// graph as the guaranteed fallback.
void cut_component(ComponentWork& w, const ComponentTopology& component, Findings& findings, Stopwatch& clock) {
  ComponentCut& cc = w.cc;
  const bool handles_only = w.options.handles_only;
  if (cc.genus == 0 && cc.boundary_loops == 1) {
    cc.method = CutMethod::already_disk;
    w.done = true;
  } else if (cc.genus == 0 && cc.boundary_loops == 0) {
    if (!handles_only) single_cut(w);
    cc.method = CutMethod::single_cut;
    w.done = true;
    clock.lap("joining");
  } else if (cc.genus == 0) {
    cc.method = CutMethod::reeb;  // no handle: only the boundaries are linked
    w.done = handles_only || link(w);
    if (w.done) prune_dangling_seams(w.graph(), w.seam);
    clock.lap("joining");
  } else if (!w.options.force_tree_cotree) {
    cut_reeb_loops(w, component, findings, clock);
  } else {
    cc.reason = "tree-cotree requested";
  }
  if (w.done) {
    cc.disk = verify(w.s, w.graph(), w.seam, handles_only);
    if (!cc.disk) cc.reason = (cc.reason.empty() ? "" : cc.reason + "; ") + "the cut did not verify as a disk";
    clock.lap("verify");
  }
  if (cc.disk && cc.method == CutMethod::reeb_tree_cotree) {
    prefer_shorter_tree_cotree(w);
    clock.lap("tree-cotree");
  }
  if (!cc.disk && !(cc.genus == 0 && cc.boundary_loops == 1)) {
    // guaranteed fallback
    w.seam = tree_cotree_cut(w.graph(), w.blocked);
    w.loops.clear();
    cc.loops = 0;
    cc.cotree_loops = 0;
    cc.method = CutMethod::tree_cotree;
    clock.lap("tree-cotree");
    cc.disk = verify(w.s, w.graph(), w.seam, false);
    clock.lap("verify");
  }
}

}  // namespace

CutResult cut_handles(const Mesh& mesh, const CutOptions& options, const VectorXi* face_polygon,
                      const SurfaceGraph* mesh_graph) {
  if (face_polygon && face_polygon->size() != mesh.face_count())
    throw std::invalid_argument("the face-to-polygon map needs one entry per face");
  CutResult result;
  Stopwatch clock(result.findings.timings);
  const TopologyReport topology = analyze_topology(mesh);
  clock.lap("topology");
  for (const ComponentTopology& component : topology.components) {
    ComponentWork w(mesh, options);
    ComponentCut& cc = w.cc;
    cc.index = component.index;
    cc.boundary_loops = component.boundary_loops();
    cc.genus = component.orientable ? component.genus : -1;
    clock.restart();
    cc.reason = prepare(w, component, face_polygon, mesh_graph);
    if (!cc.reason.empty()) {
      result.findings.warnings.push_back(
          {"component_skipped", 1, cc.index, "component " + std::to_string(cc.index) + " was not cut: " + cc.reason});
      result.components.push_back(cc);
      continue;
    }
    clock.lap("setup");
    cut_component(w, component, result.findings, clock);
    emit(w, result);
    result.components.push_back(cc);
  }
  return result;
}

}  // namespace genusmap
