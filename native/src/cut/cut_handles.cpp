#include "genusmap/cut/cut_handles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <stdexcept>

#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/boundary_linking.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/cut/parameter_linking.h"
#include "genusmap/cut/tree_cotree.h"
#include "genusmap/field/extremum_constraints.h"
#include "genusmap/field/harmonic_field.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/mesh/component_submesh.h"
#include "genusmap/mesh/validate_mesh.h"
#include "genusmap/reeb/reeb_graph.h"
#include "genusmap/topology/analyze_topology.h"
#include "genusmap/topology/graph_components.h"

namespace genusmap {

std::string to_string(LoopStyle s) {
  switch (s) {
    case LoopStyle::lee:
      return "lee";
    case LoopStyle::paragraph:
      return "paragraph";
  }
  return "?";
}
std::string to_string(JoinMethod j) {
  switch (j) {
    case JoinMethod::geodesic:
      return "geodesic";
    case JoinMethod::parameter:
      return "parameter";
  }
  return "?";
}
std::string to_string(CutMethod m) {
  switch (m) {
    case CutMethod::reeb:
      return "reeb";
    case CutMethod::reeb_tree_cotree:
      return "reeb+tree-cotree";
    case CutMethod::tree_cotree:
      return "tree-cotree";
    case CutMethod::already_disk:
      return "already-disk";
    case CutMethod::single_cut:
      return "single-cut";
    case CutMethod::skipped:
      return "skipped";
  }
  return "?";
}
std::string to_string(LoopKind k) {
  switch (k) {
    case LoopKind::handle:
      return "handle";
    case LoopKind::tunnel:
      return "tunnel";
    case LoopKind::unknown:
      return "unknown";
  }
  return "?";
}

namespace {

// Generalized winding number of the closed surface around p (1 inside, 0 outside, sign by orientation).
double winding_number(const RowMatrixX3d& V, const RowMatrixX3i& F, const Eigen::RowVector3d& p) {
  double total = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = (V.row(F(f, 0)) - p).transpose(), b = (V.row(F(f, 1)) - p).transpose(),
                          c = (V.row(F(f, 2)) - p).transpose();
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  return total / (4.0 * M_PI);
}

// A handle loop bounds a disk inside the solid, a tunnel loop one outside: tell by whether the loop's centroid lies
// inside the closed surface.
// (For a bordered component, the surface with its holes closed by cones.)
LoopKind classify_loop(const RowMatrixX3d& V, const RowMatrixX3i& F, const std::vector<int>& loop) {
  Eigen::RowVector3d centroid = Eigen::RowVector3d::Zero();
  for (int v : loop) centroid += V.row(v);
  centroid /= static_cast<double>(loop.size());
  return std::abs(winding_number(V, F, centroid)) > 0.5 ? LoopKind::handle : LoopKind::tunnel;
}

// The component cut along `seam` is one disk (handles_only: one genus-0 surface, chi + loops = 2), read from the cut
// surface's edge graph.
bool verify(const Submesh& s, const SurfaceGraph& g, const std::vector<char>& seam, bool handles_only) {
  const CutMesh cut = cut_open(s.positions, s.faces, g, seam, /*analyse=*/false);
  const GraphComponents c = graph_components(build_surface_graph(cut.positions, cut.faces));
  if (!handles_only) return c.one_disk();
  return !c.shared_vertex && c.components.size() == 1 &&
         c.components[0].euler_characteristic + c.components[0].boundary_loops == 2;
}

}  // namespace

CutResult cut_handles(const Mesh& mesh, const CutOptions& options, const VectorXi* face_polygon) {
  if (face_polygon && face_polygon->size() != mesh.face_count())
    throw std::invalid_argument("the face-to-polygon map needs one entry per face");
  CutResult result;
  Stopwatch clock(result.findings.timings);
  const TopologyReport topology = analyze_topology(mesh);
  clock.lap("topology");

  for (const ComponentTopology& component : topology.components) {
    ComponentCut cc;
    cc.index = component.index;
    cc.boundary_loops = component.boundary_loops();
    if (!component.orientable) {
      cc.genus = -1;
      cc.reason = "non-orientable (" + std::to_string(component.crosscaps) +
                  " crosscap(s)): it has no handles to cut and cannot be cut into an orientable disk chart";
      result.findings.warnings.push_back(
          {"component_skipped", 1, cc.index, "component " + std::to_string(cc.index) + " was not cut: " + cc.reason});
      result.components.push_back(cc);
      continue;
    }
    cc.genus = component.genus;
    clock.restart();
    const Submesh s = component_submesh(mesh, component.index);
    if (zero_area_surface(s.positions, s.faces)) {
      // no surface to cut (collinear or coincident vertices): no field, path or disk is defined on it
      cc.reason = "it has zero area: its " + std::to_string(s.faces.rows()) + " face(s) (first: input face " +
                  std::to_string(mesh.surface.face_origin[s.mesh_face[0]]) + ") have collinear or coincident vertices";
      result.findings.warnings.push_back(
          {"component_skipped", 1, cc.index, "component " + std::to_string(cc.index) + " was not cut: " + cc.reason});
      result.components.push_back(cc);
      continue;
    }
    const SurfaceGraph g = build_surface_graph(s.positions, s.faces);
    std::vector<char> blocked(static_cast<size_t>(g.edge_count()), 0);
    if (face_polygon)
      for (int e = 0; e < g.edge_count(); ++e) {
        const int f0 = g.edge_faces[e][0], f1 = g.edge_faces[e][1];
        blocked[e] = f0 >= 0 && f1 >= 0 && (*face_polygon)[s.mesh_face[f0]] == (*face_polygon)[s.mesh_face[f1]];
      }
    std::vector<double> weights(g.edge_length);
    for (int e = 0; e < g.edge_count(); ++e)
      if (blocked[e]) weights[e] = kBlocked;
    std::vector<char> seam(static_cast<size_t>(g.edge_count()), 0);
    std::vector<CutLoop> loops;
    auto link = [&](std::vector<char>& cuts) {
      return options.join == JoinMethod::parameter
                 ? link_boundaries_in_parameter_domain(s.positions, s.faces, g, cuts, weights)
                 : link_boundaries_geodesic(s.positions, s.faces, g, cuts, weights);
    };
    bool done = false;
    clock.lap("setup");

    if (cc.genus == 0 && cc.boundary_loops == 1) {
      cc.method = CutMethod::already_disk;
      done = true;
    } else if (cc.genus == 0 && cc.boundary_loops == 0) {
      // a closed genus-0 component opens into a disk along one path; the path between the two farthest vertices is
      // where Lee's field has its source and sink
      if (!options.handles_only) {
        const auto ends = farthest_pair(g);
        const ShortestPaths sp = shortest_paths(g, {ends[0]}, weights);
        if (sp.distance[ends[1]] < kBlocked) {
          std::vector<int> path = sp.path_to_source(ends[1]);
          // A cut along one edge would leave a two-edge boundary (both copies of the edge join the same two
          // vertices), which is no triangle mesh: on small meshes, where the farthest vertices are neighbours, the
          // path goes on over one more edge (to the neighbour of its end farthest from its start).
          if (path.size() == 2) {
            int next = -1;
            double best = -1.0;
            for (int k = g.vertex_edge_start[path[1]]; k < g.vertex_edge_start[path[1] + 1]; ++k) {
              const int e = g.vertex_edges[k];
              const int w = g.other_vertex(e, path[1]);
              if (w == path[0] || blocked[e]) continue;
              const double d = (s.positions.row(w) - s.positions.row(path[0])).norm();
              if (d > best) best = d, next = w;
            }
            if (next >= 0) path.push_back(next);
          }
          if (path.size() >= 3)
            for (size_t i = 0; i + 1 < path.size(); ++i) seam[find_edge(g, path[i], path[i + 1])] = 1;
        }
      }
      cc.method = CutMethod::single_cut;
      done = true;
      clock.lap("joining");
    } else if (cc.genus == 0) {
      cc.method = CutMethod::reeb;  // no handle: only the boundaries are linked
      done = options.handles_only || link(seam);
      if (done) prune_dangling_seams(g, seam);
      clock.lap("joining");
    } else if (!options.force_tree_cotree) {
      // The Reeb analysis runs on the component with its holes closed by cones, so holes add no Reeb loops. Handle
      // loops use only the component's own edges, never a boundary edge (cutting there would cut nothing: the loop
      // would act as an arc between boundary points) and never a blocked one.
      const FilledSurface filled = fill_holes(s.positions, s.faces, g);
      const SurfaceGraph gc = filled.cones > 0 ? build_surface_graph(filled.positions, filled.faces) : g;
      std::vector<int> edge_in_component(static_cast<size_t>(gc.edge_count()), -1);
      std::vector<double> loop_weights(static_cast<size_t>(gc.edge_count()), kBlocked);
      std::vector<char> loop_blocked(static_cast<size_t>(gc.edge_count()), 1);
      for (int e = 0; e < gc.edge_count(); ++e) {
        const auto [a, b] = gc.edge_vertices[e];
        if (a >= filled.original_vertices || b >= filled.original_vertices) continue;
        const int original = filled.cones > 0 ? find_edge(g, a, b) : e;
        edge_in_component[e] = original;
        if (original < 0 || g.is_boundary(original) || !(weights[original] < kBlocked)) continue;
        loop_weights[e] = gc.edge_length[e];
        loop_blocked[e] = 0;
      }
      // Loops keep off boundary vertices: through a boundary vertex a loop would pinch the surface against the hole,
      // and on meshes with many small holes that cuts off slivers between holes.
      std::vector<char> on_boundary = boundary_vertices(g);  // the cone vertices after them are not
      on_boundary.resize(static_cast<size_t>(gc.vertex_count), 0);
      for (int e = 0; e < gc.edge_count(); ++e)
        if (on_boundary[gc.edge_vertices[e][0]] || on_boundary[gc.edge_vertices[e][1]]) {
          loop_weights[e] = kBlocked;
          loop_blocked[e] = 1;
        }
      std::vector<char> usable(static_cast<size_t>(gc.vertex_count), 0);  // has an edge a loop may use
      for (int e = 0; e < gc.edge_count(); ++e)
        if (!loop_blocked[e]) usable[gc.edge_vertices[e][0]] = usable[gc.edge_vertices[e][1]] = 1;
      for (int v = 0; v < gc.vertex_count; ++v) usable[v] = usable[v] && !on_boundary[v];
      std::vector<char> seam_c(static_cast<size_t>(gc.edge_count()), 0);
      auto allowed = [&](const std::vector<int>& cycle) {
        for (int e : cycle_edges(gc, cycle))
          if (loop_blocked[e]) return false;
        return true;
      };
      // Lee: f = 0 at a source, 1 at a sink, the farthest pair. Para-Graph: f = 0 at the source and 1 at the tip of
      // every protrusion (constrained extrema with equal values).
      const auto seeds = farthest_pair(gc);
      clock.lap("seeds");
      std::vector<int> constrained{seeds[0]};
      std::vector<double> values{0.0};
      if (options.loop_style == LoopStyle::paragraph) {
        for (int tip : protrusion_extrema(gc, seeds[0]).maxima)
          if (tip != seeds[0]) constrained.push_back(tip);
      } else {
        constrained.push_back(seeds[1]);
      }
      values.resize(constrained.size(), 1.0);
      const Eigen::VectorXd f = harmonic_field(filled.positions, filled.faces, gc, constrained, values);
      clock.lap("field");
      const ReebGraph reeb = reeb_graph(gc, f);
      cc.reeb_loops = reeb.loop_count();
      cc.critical_points = static_cast<int>(reeb.critical_vertices.size());
      clock.lap("reeb");
      const std::vector<ReebCycle> reeb_cycles = reeb.cycle_basis();
      // Two passes: the chosen style first; if its loops leave some handle uncut (an early loop can make a later
      // cycle's loops dependent), everything is redone with the other style first.
      for (int pass = 0; pass < 2 && cc.loops < cc.genus; ++pass) {
        const bool lee_first = (options.loop_style == LoopStyle::lee) == (pass == 0);
        if (pass == 1) {
          std::fill(seam_c.begin(), seam_c.end(), 0);
          std::fill(seam.begin(), seam.end(), 0);
          loops.clear();
          cc.loops = 0;
        }
        for (const ReebCycle& reeb_cycle : reeb_cycles) {
          if (cc.loops == cc.genus) break;
          // Lee: one walk around the cycle. Para-Graph: the meridian on the closing arc, else on another of its arcs.
          // When the chosen style's loop is not independent of the loops already cut (Lee's loops share tree paths of
          // the Reeb graph), the other style's loop of the same Reeb cycle is tried.
          std::vector<std::vector<int>> candidates;
          auto add_lee = [&] {
            candidates.push_back(lee_loop_walk(gc, filled.positions, reeb, reeb_cycle, loop_weights));
          };
          auto add_meridians = [&] {
            for (auto it = reeb_cycle.arcs.rbegin(); it != reeb_cycle.arcs.rend(); ++it)
              candidates.push_back(meridian_walk(gc, reeb, reeb.arcs[*it]));
          };
          if (lee_first) {
            add_lee();
            add_meridians();
          } else {
            add_meridians();
            add_lee();
          }
          std::vector<std::vector<int>> cycles;
          for (std::vector<int>& walk : candidates) {
            // a contour can cross a closed hole: leave out the vertices no loop may use (cones, boundary corners with
            // only boundary edges) and route around them instead
            walk.erase(std::remove_if(walk.begin(), walk.end(), [&](int v) { return !usable[v]; }), walk.end());
            if (walk.size() < 3) continue;
            walk = route_on_allowed_edges(gc, walk, loop_weights);
            for (std::vector<int>& c : simple_cycles(walk)) cycles.push_back(std::move(c));
          }
          for (const std::vector<int>& cycle : cycles) {
            // independent: the closed surface stays connected; and the surface itself too (through a hole's cone two
            // parts could still meet)
            auto independent = [&](const std::vector<int>& c) {
              return allowed(c) && keeps_connected(gc, seam_c, c) && (filled.cones == 0 || keeps_connected(g, seam, c));
            };
            if (!independent(cycle)) continue;
            CutLoop loop;
            loop.vertices = cycle;
            clock.lap("loops");
            if (options.smoothing) {
              std::vector<char> fixed = loop_blocked;
              for (int e = 0; e < gc.edge_count(); ++e) fixed[e] = fixed[e] || seam_c[e];
              std::vector<int> smooth =
                  min_cut_smoothing(gc, filled.positions, filled.faces, cycle, fixed, options.smoothing_options);
              if (smooth != cycle && independent(smooth)) {
                loop.vertices = std::move(smooth);
                loop.smoothed = true;
              }
              clock.lap("smoothing");
            }
            for (int e : cycle_edges(gc, loop.vertices)) {
              seam_c[e] = 1;
              seam[edge_in_component[e]] = 1;
            }
            loop.length = mesh.frame.length(cycle_length(s.positions, loop.vertices));  // in input units
            loop.kind = classify_loop(filled.positions, filled.faces, loop.vertices);
            loop.component = component.index;
            loops.push_back(std::move(loop));
            ++cc.loops;
            break;
          }
          clock.lap("loops");
        }
      }
      if (cc.loops < cc.genus) {
        cc.reason = "the Reeb graph (" + std::to_string(cc.reeb_loops) + " loops) gave " + std::to_string(cc.loops) +
                    " of " + std::to_string(cc.genus) + " independent non-separating loops";
        if (cc.loops > 0 && !options.handles_only) {
          // keep the Reeb loops; the tree-cotree cut graph of the surface cut along them does the rest
          const CutMesh partial = cut_open(s.positions, s.faces, g, seam);
          const SurfaceGraph pg = build_surface_graph(partial.positions, partial.faces);
          std::vector<int> original(static_cast<size_t>(pg.edge_count()));
          std::vector<char> partial_blocked(static_cast<size_t>(pg.edge_count()), 0);
          for (int e = 0; e < pg.edge_count(); ++e) {
            original[e] = find_edge(g, partial.vertex_origin[pg.edge_vertices[e][0]],
                                    partial.vertex_origin[pg.edge_vertices[e][1]]);
            partial_blocked[e] = original[e] < 0 || blocked[original[e]];
          }
          const std::vector<char> rest = tree_cotree_cut(pg, partial_blocked);
          for (int e = 0; e < pg.edge_count(); ++e)
            if (rest[e] && original[e] >= 0) seam[original[e]] = 1;
          prune_dangling_seams(g, seam);
          cc.method = CutMethod::reeb_tree_cotree;
          cc.reason += "; the remaining handles were cut by the tree-cotree cut graph";
          done = true;
          clock.lap("tree-cotree");
        }
      } else {
        cc.method = CutMethod::reeb;
        done = options.handles_only || link(seam);
        if (!done) cc.reason = "linking the boundaries of the cut surface failed";
        if (done && !options.handles_only) prune_dangling_seams(g, seam);
        clock.lap("joining");
      }
    } else {
      cc.reason = "tree-cotree requested";
    }

    if (done) {
      cc.disk = verify(s, g, seam, options.handles_only);
      if (!cc.disk) cc.reason = (cc.reason.empty() ? "" : cc.reason + "; ") + "the cut did not verify as a disk";
      clock.lap("verify");
    }
    if (cc.disk && cc.method == CutMethod::reeb_tree_cotree) {
      // a partial Reeb cut completed by tree-cotree is kept only if it is shorter than the plain tree-cotree cut
      const std::vector<char> plain = tree_cotree_cut(g, blocked);
      double partial_length = 0.0, plain_length = 0.0;
      for (int e = 0; e < g.edge_count(); ++e) {
        partial_length += seam[e] ? g.edge_length[e] : 0.0;
        plain_length += plain[e] ? g.edge_length[e] : 0.0;
      }
      if (plain_length < partial_length && verify(s, g, plain, false)) {
        seam = plain;
        loops.clear();
        cc.loops = 0;
        cc.method = CutMethod::tree_cotree;
        cc.reason += ", but the plain tree-cotree cut graph is shorter and was used";
      }
      clock.lap("tree-cotree");
    }
    if (!cc.disk && cc.genus >= 0 && !(cc.genus == 0 && cc.boundary_loops == 1)) {
      // guaranteed fallback
      seam = tree_cotree_cut(g, blocked);
      loops.clear();
      cc.loops = 0;
      cc.method = CutMethod::tree_cotree;
      clock.lap("tree-cotree");
      cc.disk = verify(s, g, seam, false);
      clock.lap("verify");
    }
    for (int e = 0; e < g.edge_count(); ++e) {
      if (!seam[e]) continue;
      result.seams.push_back({s.mesh_vertex[g.edge_vertices[e][0]], s.mesh_vertex[g.edge_vertices[e][1]]});
      result.seam_length += mesh.frame.length(g.edge_length[e]);  // in input units
    }
    for (CutLoop& loop : loops) {
      for (int& v : loop.vertices) v = s.mesh_vertex[v];
      result.loops.push_back(std::move(loop));
    }
    if (!cc.disk)
      result.findings.warnings.push_back(
          {"cut_not_verified", 1, cc.index,
           "component " + std::to_string(cc.index) + " could not be cut into a verified disk: " + cc.reason});
    else if ((cc.method == CutMethod::tree_cotree || cc.method == CutMethod::reeb_tree_cotree) && !cc.reason.empty())
      result.findings.warnings.push_back(
          {"cut_fallback", 1, cc.index,
           "component " + std::to_string(cc.index) + " used the tree-cotree fallback: " + cc.reason});
    result.components.push_back(cc);
  }
  return result;
}

}  // namespace genusmap
