#include "genusmap/uv/unwrap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "bijective_conformal_start.h"
#include "chart.h"
#include "chart_cones.h"
#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/mesh/validate_mesh.h"
#include "genusmap/topology/graph_components.h"
#include "genusmap/topology/polygon_numbering.h"
#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/conformal_map.h"
#include "genusmap/uv/distortion_cones.h"
#include "genusmap/uv/fixed_boundary_map.h"
#include "genusmap/uv/pack_charts.h"
#include "genusmap/uv/symmetric_dirichlet.h"
#include "genusmap/uv/uv_overlaps.h"
#include "kept_hole_seams.h"

namespace genusmap {

namespace {

using uv_internal::bijective_conformal_start;
using uv_internal::Chart;
using uv_internal::ConedChart;
using uv_internal::count_flips;
using uv_internal::normalise;
using uv_internal::scaled_to_area;

// Charts: the face components of the cut surface, each as its own arrays. face_chart: per cut face, its chart.
std::vector<Chart> make_charts(const CutMesh& cut, const SurfaceGraph& cut_graph, std::vector<int>& face_chart) {
  const int mw = static_cast<int>(cut.faces.rows());
  const int chart_count = face_components(cut_graph, face_chart);
  std::vector<Chart> charts(static_cast<size_t>(chart_count));
  {
    std::vector<int> local(static_cast<size_t>(cut.positions.rows()), -1);
    std::vector<std::vector<std::array<int, 3>>> faces(static_cast<size_t>(chart_count));
    for (int f = 0; f < mw; ++f) {
      Chart& c = charts[face_chart[f]];
      std::array<int, 3> tri;
      for (int k = 0; k < 3; ++k) {
        const int v = cut.faces(f, k);
        if (local[v] < 0) {
          local[v] = static_cast<int>(c.work_vertex.size());
          c.work_vertex.push_back(v);
        }
        tri[k] = local[v];
      }
      faces[face_chart[f]].push_back(tri);
      c.cut_face.push_back(f);
    }
    for (int i = 0; i < chart_count; ++i) {
      Chart& c = charts[i];
      c.V.resize(static_cast<Eigen::Index>(c.work_vertex.size()), 3);
      for (size_t v = 0; v < c.work_vertex.size(); ++v) {
        c.V.row(static_cast<Eigen::Index>(v)) = cut.positions.row(c.work_vertex[v]);
        c.work_vertex[v] = cut.vertex_origin[c.work_vertex[v]];
      }
      c.F.resize(static_cast<Eigen::Index>(faces[i].size()), 3);
      for (size_t f = 0; f < faces[i].size(); ++f)
        for (int k = 0; k < 3; ++k) c.F(static_cast<Eigen::Index>(f), k) = faces[i][f][k];
    }
  }
  return charts;
}

// A chart's conformal map computed ahead (when its cones were checked), per chart vertex.
struct ConformalStart {
  RowMatrixX2d uv;
  std::string name;
  bool none_bijective = false;  // the chart's conformal maps were tried: none is bijective
};

// A start map for the refinement: its UVs and name, its flipped triangles (-1: there is none) and its energy.
struct StartMap {
  RowMatrixX2d uv;
  std::string name;
  int flips = -1;
  double energy = std::numeric_limits<double>::infinity();
};

// The chart mapped with interior weights `w` onto a fixed boundary of the given shape.
RowMatrixX2d fixed_map(const Chart& c, const SurfaceGraph& graph, const std::vector<int>& loop, InteriorWeights w,
                       BoundaryShape shape, BoundarySpacing spacing) {
  const RowMatrixX2d boundary = map_boundary(c.V, loop, shape, spacing);
  return fixed_boundary_map(c.V, c.F, graph, loop, boundary, w);
}

// The methods that map in one step (a fixed boundary, conformal, BFF): sets `uv` and the report's method and returns
// true; false for the automatic method. `known_uv`: the conformal map computed with the chart's cones, or empty.
bool map_in_one_step(const Chart& c, const SurfaceGraph& graph, const std::vector<int>& loop,
                     const UnwrapOptions& options, const RowMatrixX2d& known_uv, ChartReport& report,
                     RowMatrixX2d& uv) {
  switch (options.method) {
    case UnwrapMethod::tutte:
      report.method = "tutte";
      uv = fixed_map(c, graph, loop, InteriorWeights::uniform, options.boundary, options.spacing);
      return true;
    case UnwrapMethod::mean_value:
      report.method = "mvc";
      uv = fixed_map(c, graph, loop, InteriorWeights::mean_value, options.boundary, options.spacing);
      return true;
    case UnwrapMethod::harmonic:
      report.method = "harmonic";
      uv = fixed_map(c, graph, loop, InteriorWeights::cotan, options.boundary, options.spacing);
      return true;
    case UnwrapMethod::conformal:
      report.method = "conformal";
      uv = known_uv.rows() > 0 ? known_uv : conformal_map(c.V, c.F, graph, loop);
      return true;
    case UnwrapMethod::boundary_first:
      report.method = "bff";
      uv = known_uv.rows() > 0 ? known_uv : boundary_first_flattening(c.V, c.F, graph, loop);
      return true;
    case UnwrapMethod::automatic:
      return false;
  }
  return false;
}

// The conformal map that keeps the boundary's lengths (BFF) as a start: the one computed with the chart's cones, else
// one verified bijective now (no flipped triangle and a simple boundary polygon, so degree 1 everywhere); flips -1
// when there is none.
StartMap conformal_start(const Chart& c, const SurfaceGraph& graph, const std::vector<int>& loop,
                         const UnwrapOptions& options, const RowMatrixX2d& known_uv, const std::string& known_name) {
  StartMap start;
  start.uv = known_uv;
  start.name = known_name;
  if (start.uv.rows() == 0)
    start.uv = bijective_conformal_start(c.V, c.F, graph, loop, options.balance_steps, &start.name);
  if (start.uv.rows() > 0) {
    start.energy = symmetric_dirichlet_energy(c.V, c.F, scaled_to_area(c, start.uv));
    start.flips = 0;
  }
  return start;
}

// The positive-weight maps onto a circle, bijective by Tutte's theorem (in floating point a very compressed one can
// still hold a zero-area triangle). Of these the flip-free one with the lowest energy (clamped cotangent weights can
// compress a region of long thin triangles a billion times more than uniform weights do), else the one with the
// fewest flips.
StartMap circle_start(const Chart& c, const SurfaceGraph& graph, const std::vector<int>& loop,
                      const UnwrapOptions& options) {
  StartMap best;
  for (InteriorWeights w : {InteriorWeights::cotan, InteriorWeights::mean_value, InteriorWeights::uniform}) {
    RowMatrixX2d candidate = fixed_map(c, graph, loop, w, BoundaryShape::circle, options.spacing);
    const int flips = count_flips(c.F, candidate);
    const double energy = flips == 0 ? symmetric_dirichlet_energy(c.V, c.F, scaled_to_area(c, candidate))
                                     : std::numeric_limits<double>::infinity();
    if (best.flips < 0 || flips < best.flips || (flips == 0 && energy < best.energy)) {
      best.flips = flips;
      best.energy = energy;
      best.uv = std::move(candidate);
      best.name = w == InteriorWeights::cotan ? "harmonic" : w == InteriorWeights::mean_value ? "mvc" : "tutte";
    }
  }
  return best;
}

// Maps one disk chart. Returns the UVs and fills the report's method, iterations and note.
RowMatrixX2d map_chart(const Chart& c, const SurfaceGraph& graph, const std::vector<int>& loop,
                       const UnwrapOptions& options, const ConformalStart& known, double progress_from,
                       double progress_to, ChartReport& report, std::vector<StageTime>& timings) {
  // the map already computed for the chart (while its cones were checked), if any
  static const RowMatrixX2d none;
  const RowMatrixX2d& known_uv = known.uv.rows() == c.V.rows() ? known.uv : none;
  {
    RowMatrixX2d uv;
    if (map_in_one_step(c, graph, loop, options, known_uv, report, uv)) return uv;
  }
  // Automatic: a bijective start, then the flip-free refinement. The candidate starts are the conformal map (BFF)
  // and the circle maps; the one with the lower energy is refined: BFF is often near the optimum, the circle maps are
  // better when many holes were linked into one long boundary.
  StartMap first = options.start_from_conformal && !known.none_bijective
                       ? conformal_start(c, graph, loop, options, known_uv, known.name)
                       : StartMap{};
  // A refinement that ends far from isometric (its boundary jammed against itself, e.g. many holes linked into one
  // long boundary) is tried again from the other start; the lower energy wins. A conformal start already below that
  // needs no circle map at all: the refinement only lowers the energy.
  constexpr double kPoorEnergy = 20.0;  // symmetric Dirichlet is 4 for an isometry
  StartMap circle = first.flips < 0 || first.energy > kPoorEnergy ? circle_start(c, graph, loop, options) : StartMap{};
  // Refine from the start with the lower energy; the other one, if flip-free, is kept as a second chance (below).
  StartMap second;
  if (circle.flips == 0) {
    if (first.flips < 0 || circle.energy < first.energy) std::swap(first, circle);
    second = std::move(circle);
  } else if (first.flips < 0) {
    report.method = circle.name;
    report.note = "every bijective start map has " + std::to_string(circle.flips) +
                  " numerically collapsed triangle(s); the refinement needs a flip-free start, so the " + circle.name +
                  " map is kept";
    return circle.uv;
  }
  const RowMatrixX2d start = std::move(first.uv);
  std::string start_name = std::move(first.name);
  RefineOptions refine;
  refine.max_iterations = options.iterations;
  refine.tolerance = options.tolerance;
  refine.target_energy = options.target_energy;
  refine.prevent_overlap = options.prevent_overlap;
  refine.conformal_weight = options.conformal_weight;
  refine.progress = options.progress;
  refine.progress_from = progress_from;
  refine.progress_to = progress_to;
  RefineResult r = refine_symmetric_dirichlet(c.V, c.F, graph, loop, start, refine);
  timings.insert(timings.end(), r.timings.begin(), r.timings.end());
  if (r.energy > kPoorEnergy && second.uv.rows() == start.rows() && second.name != start_name) {
    RefineResult other = refine_symmetric_dirichlet(c.V, c.F, graph, loop, second.uv, refine);
    timings.insert(timings.end(), other.timings.begin(), other.timings.end());
    const int total = r.iterations + other.iterations;
    if (other.energy < r.energy) {
      r = std::move(other);
      start_name = second.name;
    }
    r.iterations = total;
  }
  report.method = r.iterations == 0 && r.stop == RefineStop::target_reached
                      ? start_name + " (within the target energy, not refined)"
                      : "symmetric-dirichlet from " + start_name;
  report.iterations = r.iterations;
  report.initial_energy = r.initial_energy;
  if (r.stop == RefineStop::proxy_solve_failed) report.note = "refinement stopped: " + to_string(r.stop);
  return r.uv;
}

// Refuses option values no stage can use.
void check_options(const UnwrapOptions& options, Eigen::Index triangles, const VectorXi* tri_polygon, int vertices) {
  if (options.iterations < 0) throw std::invalid_argument("iterations must be >= 0");
  if (options.balance_steps < 0) throw std::invalid_argument("balance_steps must be >= 0");
  if (!(options.target_energy >= 0.0)) throw std::invalid_argument("target_energy must be >= 0");
  if (!(options.margin >= 0.0 && options.margin < 0.25)) throw std::invalid_argument("margin must be in [0, 0.25)");
  // room after the user's polygons for one of the working surface's own per filled hole (at most one per vertex)
  if (tri_polygon)
    check_tri_polygon(*tri_polygon, triangles,
                      std::numeric_limits<int>::max() - 1 - static_cast<std::int64_t>(vertices));
  if (options.cones.max_cones < 0) throw std::invalid_argument("max_cones must be >= 0");
  if (!(options.cones.max_scale >= 1.0)) throw std::invalid_argument("max_scale must be >= 1");
  if (options.cones.max_rejected < 0) throw std::invalid_argument("max_rejected must be >= 0");
}

// The surface the cut and the maps work on: the mesh, and with automatic seams a virtual cone (a new vertex at the
// hole's centroid) closing every hole but the longest of its component, for the cut and the map only: the cut then
// needs no seam to reach those holes, the map keeps them inside the chart, and the cone triangles, kept flip-free
// like all others, stop a hole from folding over the rest. Faces 0..m-1 and vertices 0..n-1 are the mesh's.
struct WorkingSurface {
  RowMatrixX3d V;
  RowMatrixX3i F;
  int m = 0, n = 0;       // the mesh's face and vertex counts
  int filled_holes = 0;   // holes closed by a cone
  VectorXi polygon;       // per face: the user's polygon, one more per cone (empty: each face is its own polygon)
  std::vector<char> rim;  // per vertex: on a closed hole's rim (empty when none was closed)
  SurfaceGraph filled;    // the graph of V, F when holes were closed
  const SurfaceGraph* mesh_graph = nullptr;  // the mesh's graph otherwise
  const SurfaceGraph& graph() const { return filled_holes > 0 ? filled : *mesh_graph; }
  int face_count() const { return static_cast<int>(F.rows()); }
};

// The holes the working surface closes: every boundary loop of three or more vertices but the longest of its
// component.
std::vector<std::vector<int>> holes_to_close(const ManifoldSurface& s, const SurfaceGraph& graph,
                                             const RowMatrixX3d& V) {
  const std::vector<std::vector<int>> holes = boundary_loops(graph);
  std::vector<int> longest(static_cast<size_t>(s.component_count()), -1);
  std::vector<double> length(holes.size(), 0.0);
  std::vector<int> component(holes.size(), -1);
  for (size_t h = 0; h < holes.size(); ++h) {
    const std::vector<int>& loop = holes[h];
    for (size_t i = 0; i < loop.size(); ++i) length[h] += (V.row(loop[(i + 1) % loop.size()]) - V.row(loop[i])).norm();
    const int e = find_edge(graph, loop[0], loop[1 % loop.size()]);
    const int f = e < 0 ? -1 : std::max(graph.edge_faces[e][0], graph.edge_faces[e][1]);
    component[h] = f < 0 ? -1 : s.face_component[f];
    if (component[h] >= 0 && (longest[component[h]] < 0 || length[h] > length[longest[component[h]]]))
      longest[component[h]] = static_cast<int>(h);
  }
  std::vector<std::vector<int>> closed;
  for (size_t h = 0; h < holes.size(); ++h)
    if (component[h] >= 0 && longest[component[h]] != static_cast<int>(h) && holes[h].size() >= 3)
      closed.push_back(holes[h]);
  return closed;
}

// Polygon of each working face: the user's polygons, and one per cone, so no seam runs between two cone faces
// (through an apex). Empty when each face is its own polygon.
VectorXi working_polygons(const Mesh& mesh, const WorkingSurface& w, const VectorXi* tri_polygon) {
  VectorXi polygon;
  if (!tri_polygon && w.filled_holes == 0) return polygon;
  polygon.resize(w.face_count());
  int next = 0;
  for (int f = 0; f < w.m; ++f) {
    polygon[f] = tri_polygon ? (*tri_polygon)[mesh.surface.face_origin[f]] : f;
    next = std::max(next, polygon[f] + 1);
  }
  for (int f = w.m; f < w.face_count(); ++f) polygon[f] = next + (w.F(f, 2) - w.n);  // corner 2: the cone's apex
  return polygon;
}

// 0. The working surface (holes closed only with automatic seams and options.fill_holes).
WorkingSurface working_surface(const Mesh& mesh, const SurfaceGraph& graph, const UnwrapOptions& options,
                               bool user_seams, const VectorXi* tri_polygon) {
  WorkingSurface w;
  w.V = mesh.positions;
  w.F = mesh.surface.faces;
  w.m = mesh.face_count();
  w.n = mesh.vertex_count();
  w.mesh_graph = &graph;
  if (!user_seams && options.fill_holes) {
    const std::vector<std::vector<int>> closed = holes_to_close(mesh.surface, graph, w.V);
    w.filled_holes = static_cast<int>(closed.size());
    if (w.filled_holes > 0) {
      FilledSurface filled = cap_holes(w.V, w.F, closed);
      w.V = std::move(filled.positions);
      w.F = std::move(filled.faces);
      w.filled = build_surface_graph(w.V, w.F);
      w.rim.assign(static_cast<size_t>(w.V.rows()), 0);
      for (const std::vector<int>& hole : closed)
        for (int v : hole) w.rim[v] = 1;
    }
  }
  w.polygon = working_polygons(mesh, w, tri_polygon);
  return w;
}

// Per working edge: which edges are seams, and which stage made them.
struct SeamFlags {
  std::vector<char> seam;   // cut along it: the user's, the handle cut's and the cones' seams
  std::vector<char> added;  // made by the handle cut
  std::vector<char> cone;   // joins a distortion cone to its chart's boundary
};

// The working surface cut open along seams, with its graph.
struct CutSurface {
  CutMesh mesh;
  SurfaceGraph graph;
  std::vector<int> vertex_rank;  // per working vertex: the handle cut's field elimination step (empty: no field)
};

CutSurface cut_along(const WorkingSurface& w, const std::vector<char>& seam) {
  CutSurface cut;
  cut.mesh = cut_open(w.V, w.F, w.graph(), seam, /*analyse=*/false);
  cut.graph = build_surface_graph(cut.mesh.positions, cut.mesh.faces);
  return cut;
}

// Cut Handles on the charts the seams so far make: `cut`, or the working surface itself when null. Its seams are
// flagged in `flags`; its per-component cut, warnings and timings go to `result`. Returns per working vertex the
// elimination step of the handle cut's field factorization (CutResult::vertex_rank; empty if it solved none).
std::vector<int> add_handle_cut(const Mesh& mesh, const WorkingSurface& w, const CutSurface* cut,
                                const UnwrapOptions& options, SeamFlags& flags, UnwrapResult& result,
                                Stopwatch& clock) {
  // The charts as a Mesh for the handle cut: the mesh itself (no seams, no filled holes: already built), else built
  // from the working surface (no seams) or from its cut.
  const bool the_mesh = !cut && w.filled_holes == 0;
  Mesh rebuilt;
  if (!the_mesh) {
    MeshBuildOptions build;
    build.halfedge = false;
    rebuilt = cut ? build_mesh(cut->mesh.positions, cut->mesh.faces, build) : build_mesh(w.V, w.F, build);
  }
  const Mesh& charts = the_mesh ? mesh : rebuilt;
  auto working_vertex = [&](int v) {  // a vertex of `charts` -> the working surface's
    if (the_mesh) return v;
    const int built = charts.surface.vertex_origin[v];
    return cut ? static_cast<int>(cut->mesh.vertex_origin[built]) : built;
  };
  VectorXi chart_polygon;
  if (w.polygon.size() > 0) {
    chart_polygon.resize(charts.face_count());
    for (int f = 0; f < charts.face_count(); ++f)
      chart_polygon[f] = w.polygon[the_mesh ? f : charts.surface.face_origin[f]];
  }
  clock.lap("cut open");
  const CutResult handle_cut = cut_handles(charts, options.cut, w.polygon.size() > 0 ? &chart_polygon : nullptr,
                                           the_mesh ? w.mesh_graph : nullptr);
  for (const auto& [a, b] : handle_cut.seams) {
    const int e = find_edge(w.graph(), working_vertex(a), working_vertex(b));
    if (e < 0) throw std::logic_error("a handle cut seam is not an edge of the mesh");
    if (!flags.seam[e]) flags.added[e] = 1;
    flags.seam[e] = 1;
  }
  result.cut = handle_cut.components;
  result.findings.warnings.insert(result.findings.warnings.end(), handle_cut.findings.warnings.begin(),
                                  handle_cut.findings.warnings.end());
  for (const StageTime& t : handle_cut.findings.timings)
    result.findings.timings.push_back({"cut: " + t.stage, t.seconds});
  std::vector<int> rank;
  if (!handle_cut.vertex_rank.empty()) {
    rank.assign(static_cast<size_t>(w.V.rows()), -1);
    for (size_t v = 0; v < handle_cut.vertex_rank.size(); ++v)
      if (handle_cut.vertex_rank[v] >= 0) rank[working_vertex(static_cast<int>(v))] = handle_cut.vertex_rank[v];
  }
  clock.restart();
  return rank;
}

// 1. Seams: the user's, then handle cuts wherever a chart is not yet a disk. Returns the working surface cut open
//    along them. Without any seam yet the working surface is its own chart set: its graph answers, and it is cut open
//    only once, after the handle cut.
CutSurface cut_into_disks(const Mesh& mesh, const WorkingSurface& w, const UnwrapOptions& options,
                          const std::vector<std::array<int, 2>>* seams, SeamFlags& flags, UnwrapResult& result,
                          Stopwatch& clock) {
  const size_t edges = static_cast<size_t>(w.graph().edge_count());
  // user seams leave every hole open, so the working graph is the mesh's
  flags.seam = seams ? seam_flags(*w.mesh_graph, mesh.surface.vertex_origin, *seams) : std::vector<char>(edges, 0);
  flags.added.assign(edges, 0);
  flags.cone.assign(edges, 0);
  const bool any_seam = std::find(flags.seam.begin(), flags.seam.end(), 1) != flags.seam.end();
  CutSurface cut;
  if (any_seam) cut = cut_along(w, flags.seam);
  const bool all_disks = graph_components(any_seam ? cut.graph : w.graph()).all_disks();
  clock.lap("cut open");
  if (!all_disks) {
    std::vector<int> rank = add_handle_cut(mesh, w, any_seam ? &cut : nullptr, options, flags, result, clock);
    if (w.filled_holes > 0) {
      uv_internal::reroute_seams_along_kept_holes(w.F, w.graph(), w.m, flags.seam, flags.added);
      clock.lap("kept holes");
    }
    cut = cut_along(w, flags.seam);
    cut.vertex_rank = std::move(rank);
    clock.lap("cut open");
  } else if (!any_seam) {
    cut = cut_along(w, flags.seam);
    clock.lap("cut open");
  }
  return cut;
}

// The charts with what the stages learn about each.
// A chart as the seams made it, before cones were cut into it, with its graph and boundary loops.
struct PlainChart {
  Chart chart;
  SurfaceGraph graph;
  std::vector<std::vector<int>> loops;
};

struct ChartSet {
  std::vector<Chart> charts;
  std::vector<int> face_chart;                       // per working face: its chart
  std::vector<SurfaceGraph> graph;                   // per chart, once known
  std::vector<std::vector<std::vector<int>>> loops;  // per chart: its boundary loops, once known
  std::vector<char> known;                           // per chart: graph and loops are built
  std::vector<int> cones;                            // per chart: cones placed in it
  std::vector<ConformalStart> start;                 // per chart: the conformal map its cones were checked with
  std::vector<std::vector<int>> cone_edges;          // per chart: the working edges of its cone seams
  std::vector<PlainChart> plain;                     // per chart cut for cones: the chart before (else empty)
  std::vector<int> work_rank;  // per working vertex: an elimination step for the charts' systems (empty: none)
  int count() const { return static_cast<int>(charts.size()); }
  // Builds chart i's graph and loops, once.
  void know(int i) {
    if (known[i]) return;
    graph[i] = build_surface_graph(charts[i].V, charts[i].F);
    loops[i] = boundary_loops(graph[i]);
    known[i] = 1;
  }
};

// 2. Charts: the face components of the cut working surface. A chart that is the whole cut surface has its numbering
//    (both number vertices by first use, face by face): the cut's graph is its graph.
ChartSet chart_set(CutSurface cut) {
  ChartSet cs;
  cs.charts = make_charts(cut.mesh, cut.graph, cs.face_chart);
  const size_t count = cs.charts.size();
  cs.graph.resize(count);
  cs.loops.resize(count);
  cs.known.assign(count, 0);
  cs.cones.assign(count, 0);
  cs.start.resize(count);
  cs.cone_edges.resize(count);
  cs.plain.resize(count);
  cs.work_rank = std::move(cut.vertex_rank);
  if (count == 1 && cs.charts[0].F == cut.mesh.faces) {
    cs.graph[0] = std::move(cut.graph);
    cs.loops[0] = boundary_loops(cs.graph[0]);
    cs.known[0] = 1;
  }
  return cs;
}

// Per edge of a chart's graph: no seam may use it (an edge to a cone apex, along a kept hole, i.e. of a cone face,
// or a polygon's diagonal), nor any edge at a kept hole's rim: a seam through two rim vertices of a hole would cut
// the mesh between them off from the rest (one chart still, joined through the hole's cone, but a UV island of its
// own, which a packer then moves apart).
std::vector<char> blocked_edges(const WorkingSurface& w, const Chart& c, const SurfaceGraph& g) {
  const SurfaceGraph& wgraph = w.graph();
  std::vector<char> blocked(static_cast<size_t>(g.edge_count()), 0);
  for (int e = 0; e < g.edge_count(); ++e) {
    const int wa = c.work_vertex[g.edge_vertices[e][0]], wb = c.work_vertex[g.edge_vertices[e][1]];
    const int we = find_edge(wgraph, wa, wb);
    const int f0 = wgraph.edge_faces[we][0], f1 = wgraph.edge_faces[we][1];
    const bool at_rim = !w.rim.empty() && (w.rim[wa] || w.rim[wb]);
    blocked[e] = f0 >= w.m || f1 >= w.m || at_rim ||
                 (w.polygon.size() > 0 && f0 >= 0 && f1 >= 0 && w.polygon[f0] == w.polygon[f1]);
  }
  return blocked;
}

// Chart i as the seams made it: its plain form once cones were cut into it, else itself (graph and loops known).
const Chart& plain_chart(ChartSet& cs, int i, const SurfaceGraph*& graph, const std::vector<std::vector<int>>*& loops) {
  if (cs.plain[i].chart.F.rows() > 0) {
    graph = &cs.plain[i].graph;
    loops = &cs.plain[i].loops;
    return cs.plain[i].chart;
  }
  cs.know(i);
  graph = &cs.graph[i];
  loops = &cs.loops[i];
  return cs.charts[i];
}

// `plain` cut along cone seams (`cut`, of plain's vertices): the same faces, in order; a seam vertex has two copies.
Chart opened_chart(const Chart& plain, const CutMesh& cut) {
  Chart opened;
  opened.V = cut.positions;
  opened.F = cut.faces;
  opened.work_vertex.resize(static_cast<size_t>(cut.vertex_origin.size()));
  for (Eigen::Index v = 0; v < cut.vertex_origin.size(); ++v)
    opened.work_vertex[v] = plain.work_vertex[cut.vertex_origin[v]];
  opened.cut_face = plain.cut_face;
  return opened;
}

// Chart i becomes its plain form cut along the cone seams (the same faces, in order; a seam vertex has two copies),
// with the conformal map the cones were checked with; the plain form is kept for a later try with other cones.
void replace_by_cut(ChartSet& cs, int i, ConedChart&& coned) {
  if (cs.plain[i].chart.F.rows() == 0) cs.plain[i] = {std::move(cs.charts[i]), std::move(cs.graph[i]), cs.loops[i]};
  cs.charts[i] = opened_chart(cs.plain[i].chart, coned.cut);
  cs.graph[i] = std::move(coned.graph);
  cs.loops[i] = std::move(coned.loops);
  cs.known[i] = 1;
  cs.start[i] = {std::move(coned.start_uv), std::move(coned.start_name), coned.unverified};
}

// Cones for disk chart i as the seams made it (cone_chart on its plain form) within `cones`' limits; an empty
// result for a chart that takes none (not a disk, or no surface).
ConedChart chart_cones(const WorkingSurface& w, const UnwrapOptions& options, const ConeOptions& cones, ChartSet& cs,
                       int i, Stopwatch& clock) {
  const SurfaceGraph* g = nullptr;
  const std::vector<std::vector<int>>* loops = nullptr;
  const Chart& c = plain_chart(cs, i, g, loops);
  if (euler_characteristic(*g) != 1 || loops->size() != 1 || zero_area_surface(c.V, c.F)) return {};
  const std::vector<char> blocked = blocked_edges(w, c, *g);
  clock.lap("cones: setup");
  UnwrapOptions limited = options;
  limited.cones = cones;
  return uv_internal::cone_chart(c, *g, (*loops)[0], blocked, limited, part_rank(cs.work_rank, c.work_vertex), clock);
}

// Chart i takes `coned`'s cones: their seams replace its earlier cone seams among the working surface's seams.
void install_cones(const WorkingSurface& w, ChartSet& cs, int i, SeamFlags& flags, ConedChart&& coned) {
  for (int we : cs.cone_edges[i]) flags.seam[we] = flags.cone[we] = 0;
  cs.cone_edges[i].clear();
  const SurfaceGraph* g = nullptr;
  const std::vector<std::vector<int>>* loops = nullptr;
  const Chart& c = plain_chart(cs, i, g, loops);
  for (const auto& [a, b] : coned.seams) {
    const int we = find_edge(w.graph(), c.work_vertex[a], c.work_vertex[b]);
    if (we < 0 || flags.seam[we]) throw std::logic_error("a cone seam is not a new edge of the mesh");
    flags.seam[we] = 1;
    flags.cone[we] = 1;
    cs.cone_edges[i].push_back(we);
  }
  cs.cones[i] = static_cast<int>(coned.cones.size());
  if (!coned.seams.empty()) replace_by_cut(cs, i, std::move(coned));
}

// 2b. Automatic seams: cones where a conformal map would stretch a disk chart most, cut to its boundary (see
//     chart_cones.h). A cut tree keeps a disk one disk, so the charts and their numbering stay; a coned chart is
//     replaced by its own cut.
void add_cones(const WorkingSurface& w, const UnwrapOptions& options, ChartSet& cs, SeamFlags& flags,
               Stopwatch& clock) {
  report_progress(options.progress, 0.03, "cones");
  double faces_done = 0.0;
  for (int i = 0; i < cs.count(); ++i) {
    const Chart& c = cs.charts[i];
    constexpr Eigen::Index kReported = 1000;  // charts this large take long enough to report (and to cancel in)
    if (c.F.rows() >= kReported) report_progress(options.progress, 0.03 + 0.02 * faces_done / w.face_count(), "cones");
    faces_done += static_cast<double>(c.F.rows());
    ConedChart coned = chart_cones(w, options, options.cones, cs, i, clock);
    install_cones(w, cs, i, flags, std::move(coned));
  }
  clock.lap("cones: setup");
}

// Sets report.disk. False, with the report's note and a warning, for a chart that cannot be mapped: no surface, or
// not a disk. i: the chart; first_face: an input face of it, to name it.
bool mappable(const ManifoldSurface& s, int m, int i, int first_face, const Chart& c, const SurfaceGraph& g,
              const std::vector<std::vector<int>>& loops, ChartReport& report, Findings& findings) {
  const int chi = euler_characteristic(g);
  report.disk = chi == 1 && loops.size() == 1;
  if (zero_area_surface(c.V, c.F)) {
    // A component with no surface (collinear or coincident vertices) has no map; it is left out, named, and the
    // other charts are mapped as usual.
    std::string faces;
    int listed = 0;
    for (Eigen::Index f = 0; f < c.F.rows() && listed < 5; ++f) {
      if (c.cut_face[static_cast<size_t>(f)] >= m) continue;
      faces += (listed++ ? ", " : "") + std::to_string(s.face_origin[c.cut_face[static_cast<size_t>(f)]]);
    }
    if (report.faces > listed) faces += ", ...";
    report.method = "none";
    report.note = "zero area (the vertices of its " + std::to_string(report.faces) +
                  " face(s) are collinear or coincide): left unmapped, its triangles have chart -1";
    findings.warnings.push_back({"chart_zero_area", report.faces, static_cast<std::int64_t>(first_face),
                                 "component " + std::to_string(s.face_component[c.cut_face[0]]) + " (input face(s) " +
                                     faces + ") has " + report.note});
    return false;
  }
  if (!report.disk) {
    report.method = "none";
    report.note = "not a disk after cutting (chi = " + std::to_string(chi) + ", " + std::to_string(loops.size()) +
                  " boundary loops): left unmapped";
    findings.warnings.push_back(
        {"chart_not_disk", 1, static_cast<std::int64_t>(first_face),
         "chart " + std::to_string(i) + " (with input face " + std::to_string(first_face) + ") is " + report.note});
    return false;
  }
  return true;
}

// The uniform-weight map onto a circle: the fallback where a chart's map fails (a convex combination of finite
// boundary points, so finite whenever its solve succeeds).
RowMatrixX2d fallback_map(const Chart& c, const SurfaceGraph& g, const std::vector<int>& loop) {
  const RowMatrixX2d circle = map_boundary(c.V, loop, BoundaryShape::circle, BoundarySpacing::arc_length);
  return fixed_boundary_map(c.V, c.F, g, loop, circle, InteriorWeights::uniform);
}

// The chart's map (map_chart), or, with a warning, the fallback map where its solve fails or it has a non-finite UV;
// empty (report.method "none") when even the fallback has no finite map. Never a non-finite UV.
RowMatrixX2d map_or_fall_back(const Chart& c, const SurfaceGraph& g, const std::vector<int>& loop,
                              const UnwrapOptions& options, const ConformalStart& start, double from, double to, int i,
                              int first_face, ChartReport& report, std::vector<StageTime>& timings,
                              Findings& findings) {
  RowMatrixX2d uv;
  try {
    uv = map_chart(c, g, loop, options, start, from, to, report, timings);
  } catch (const std::runtime_error& e) {  // a failed solve (not Cancelled, which is passed on)
    if (dynamic_cast<const Cancelled*>(&e)) throw;
    report.note = std::string("the ") + to_string(options.method) + " map failed (" + e.what() +
                  "); the uniform-weight map onto a circle is used";
    report.method = "tutte";
    report.iterations = 0;
    uv = fallback_map(c, g, loop);
    findings.warnings.push_back({"chart_map_failed", 1, static_cast<std::int64_t>(first_face),
                                 "chart " + std::to_string(i) + ": " + report.note});
  }
  if (uv.allFinite()) return uv;
  try {
    uv = fallback_map(c, g, loop);
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const Cancelled*>(&e)) throw;
    uv.resize(0, 2);
  }
  const bool finite = uv.rows() == c.V.rows() && uv.allFinite();
  report.note = "the " + report.method + " map has non-finite UVs; " +
                (finite ? std::string("the uniform-weight map onto a circle is used")
                        : std::string("so has the uniform-weight map onto a circle: left unmapped"));
  report.method = finite ? "tutte" : "none";
  report.iterations = 0;
  findings.warnings.push_back({"chart_map_failed", 1, static_cast<std::int64_t>(first_face),
                               "chart " + std::to_string(i) + ": " + report.note});
  if (!finite) uv.resize(0, 2);
  return uv;
}

// Scales the chart's map to its 3D area and measures it into report.metrics; `real` labels the mesh's faces 0 and
// cone faces -1. A map that is not bijective gets a warning.
void measure_chart(const Chart& c, const std::vector<int>& loop, const VectorXi& real, int i, int first_face,
                   RowMatrixX2d& uv, ChartReport& report, Findings& findings) {
  normalise(c, uv);
  const CornerUV chart_corners = corner_uv(c.F, uv);
  report.metrics = uv_metrics(c.V, c.F, chart_corners, real, /*overlaps=*/false);
  // No two triangles overlap when the map is proven bijective (cone faces included; is_bijective_disk_map);
  // otherwise every candidate pair is tested.
  if (!is_bijective_disk_map(c.F, uv, loop)) {
    const OverlapCount o = count_uv_overlaps(chart_corners, real);
    report.metrics.overlaps = o.pairs;
    report.metrics.overlaps_capped = o.capped;
  }
  if (report.metrics.flipped > 0 || report.metrics.overlaps > 0) {  // only the non-bijective methods get here
    const std::string what = std::to_string(report.metrics.flipped) + " flipped triangle(s) and " +
                             std::to_string(report.metrics.overlaps) + " overlapping triangle pair(s)";
    if (report.note.empty()) report.note = "the " + report.method + " map is not bijective: " + what;
    findings.warnings.push_back({"chart_not_bijective", report.metrics.flipped + report.metrics.overlaps,
                                 static_cast<std::int64_t>(first_face),
                                 "chart " + std::to_string(i) + " (" + report.method + "): " + what +
                                     "; the auto method checks every map and falls back where one is not bijective"});
  }
}

// The charts side by side are the cut surface the UVs live on: chart i's vertices are first_vertex[i] ...
// first_vertex[i + 1] - 1 of it.
struct MappedCharts {
  std::vector<int> first_vertex;
  RowMatrixX2d uv;           // per cut-surface vertex
  std::vector<char> mapped;  // per chart: it has a map (else it is neither packed nor measured)
};

// The automatic method refines each chart towards options.target_energy: one warning for the charts whose measured
// symmetric Dirichlet energy stays above it, with the worst one's value. first_face: per chart, an input face of it.
void warn_above_target(const UnwrapOptions& options, const std::vector<int>& first_face, UnwrapResult& result) {
  if (options.method != UnwrapMethod::automatic || !(options.target_energy > 0.0)) return;
  int count = 0, worst = -1;
  for (const ChartReport& r : result.charts) {
    if (r.method == "none" || r.faces == 0 || !(r.metrics.symmetric_dirichlet > options.target_energy)) continue;
    ++count;
    if (worst < 0 || r.metrics.symmetric_dirichlet > result.charts[worst].metrics.symmetric_dirichlet) worst = r.index;
  }
  if (count == 0) return;
  const ChartReport& r = result.charts[worst];
  const std::string which =
      "chart " + std::to_string(worst) + " (with input face " + std::to_string(first_face[worst]) + ")";
  const std::string reached = "symmetric Dirichlet energy " + short_number(r.metrics.symmetric_dirichlet) +
                              " (quasi-conformal max " + short_number(r.metrics.quasi_conformal_max) + ") after " +
                              std::to_string(r.iterations) + " refinement iteration(s)";
  const std::string target = "the target " + short_number(options.target_energy);
  const std::string message =
      (count == 1
           ? which + " stays at " + reached + ", above " + target
           : std::to_string(count) + " charts stay above " + target + "; the worst, " + which + ", at " + reached) +
      " (4 is an isometry); more iterations, more cones (max_cones), a lower stretch limit (max_scale) or more "
      "seams lower it";
  result.findings.warnings.push_back({"above_target_energy", count, first_face[worst], message});
}

// 3b. A chart the automatic method leaves above the target energy takes cones again with a stricter stretch limit
//     (the square root of the last, down to kStrictestScale), each try mapped and measured, and kept if its energy
//     is lower and its map bijective, until one reaches the target. The cone prediction measures the stretch of a
//     map whose boundary is fixed in length, which the free-boundary map that follows undercuts on most charts but
//     not on all: a closed chart cut open by a short slit (a CAD cylinder, its curvature all at its caps' rims) is
//     predicted within the limit and maps far above the target.
constexpr double kStrictestScale = 1.03;

void recone_above_target(const WorkingSurface& w, ChartSet& cs, int i, const UnwrapOptions& options, SeamFlags& flags,
                         const VectorXi& real, int first_face, double done, RowMatrixX2d& uv, ChartReport& report,
                         std::vector<StageTime>& timings, Findings& findings) {
  if (options.method != UnwrapMethod::automatic || !(options.target_energy > 0.0) || options.cones.max_cones == 0)
    return;
  ConeOptions cones = options.cones;
  Stopwatch clock(timings);
  while (report.metrics.symmetric_dirichlet > options.target_energy) {
    cones.max_scale = std::sqrt(cones.max_scale);
    if (cones.max_scale < kStrictestScale) break;
    ConedChart coned = chart_cones(w, options, cones, cs, i, clock);
    if (static_cast<int>(coned.cones.size()) <= report.cones) continue;  // no cone more at this limit
    // the try is mapped beside the chart set, which takes it only if it is kept
    const SurfaceGraph* g = nullptr;
    const std::vector<std::vector<int>>* loops = nullptr;
    const Chart trial_chart = opened_chart(plain_chart(cs, i, g, loops), coned.cut);
    const ConformalStart trial_start{coned.start_uv, coned.start_name, coned.unverified};
    ChartReport trial;
    trial.index = report.index;
    trial.faces = report.faces;
    trial.disk = report.disk;
    trial.cones = static_cast<int>(coned.cones.size());
    Findings trial_findings;
    std::vector<StageTime> trial_timings;
    // progress stays where the chart's first map ended
    RowMatrixX2d trial_uv = map_or_fall_back(trial_chart, coned.graph, coned.loops[0], options, trial_start, done, done,
                                             i, first_face, trial, trial_timings, trial_findings);
    if (trial_uv.rows() > 0)
      measure_chart(trial_chart, coned.loops[0], real, i, first_face, trial_uv, trial, trial_findings);
    clock.lap("cones: retry");
    if (trial_uv.rows() == 0 || trial.metrics.flipped > 0 || trial.metrics.overlaps > 0 ||
        !(trial.metrics.symmetric_dirichlet < report.metrics.symmetric_dirichlet))
      continue;
    install_cones(w, cs, i, flags, std::move(coned));
    uv = std::move(trial_uv);
    report = std::move(trial);
    add_timings(timings, trial_timings);
    for (Finding& f : trial_findings.warnings) findings.warnings.push_back(std::move(f));
  }
}

// 3. Maps every chart (3b where it stays above the target), then lays the charts side by side.
MappedCharts map_charts(const WorkingSurface& w, ChartSet& cs, const UnwrapOptions& options, SeamFlags& flags,
                        const ManifoldSurface& s, UnwrapResult& result) {
  const int chart_count = cs.count();
  std::vector<RowMatrixX2d> chart_uv(static_cast<size_t>(chart_count));
  MappedCharts out;
  out.mapped.assign(static_cast<size_t>(chart_count), 0);
  result.charts.resize(static_cast<size_t>(chart_count));
  const int mw = w.face_count();
  std::vector<int> first_face(static_cast<size_t>(chart_count), -1);  // per chart: an input face of it
  double done = 0.0;
  for (int i = 0; i < chart_count; ++i) {
    const Chart& c = cs.charts[i];
    ChartReport& report = result.charts[i];
    report.index = i;
    report.cones = cs.cones[i];
    VectorXi real(c.F.rows());  // metrics label: 0 for the mesh's faces, -1 for cone faces
    for (Eigen::Index f = 0; f < c.F.rows(); ++f) real[f] = c.cut_face[static_cast<size_t>(f)] < w.m ? 0 : -1;
    report.faces = static_cast<int>((real.array() == 0).count());
    const double from = 0.05 + 0.9 * done / mw, to = 0.05 + 0.9 * (done + c.F.rows()) / mw;
    done += static_cast<double>(c.F.rows());
    report_progress(options.progress, from, "mapping");
    cs.know(i);
    first_face[i] = s.face_origin[c.cut_face[0]];  // cone faces come after the mesh's, so this is one of them
    if (!mappable(s, w.m, i, first_face[i], c, cs.graph[i], cs.loops[i], report, result.findings)) continue;
    const std::vector<int>& loop = cs.loops[i][0];
    std::vector<StageTime> refine_timings;
    RowMatrixX2d uv = map_or_fall_back(c, cs.graph[i], loop, options, cs.start[i], from, to, i, first_face[i], report,
                                       refine_timings, result.findings);
    if (uv.rows() == 0) continue;
    measure_chart(c, loop, real, i, first_face[i], uv, report, result.findings);
    recone_above_target(w, cs, i, options, flags, real, first_face[i], to, uv, report, refine_timings, result.findings);
    add_timings(result.findings.timings, refine_timings);
    chart_uv[i] = std::move(uv);
    out.mapped[i] = 1;
  }
  out.first_vertex.assign(static_cast<size_t>(chart_count) + 1, 0);
  for (int i = 0; i < chart_count; ++i)
    out.first_vertex[i + 1] = out.first_vertex[i] + static_cast<int>(cs.charts[i].V.rows());
  out.uv = RowMatrixX2d::Zero(out.first_vertex[chart_count], 2);
  for (int i = 0; i < chart_count; ++i)
    if (out.mapped[i]) out.uv.middleRows(out.first_vertex[i], cs.charts[i].V.rows()) = chart_uv[i];
  warn_above_target(options, first_face, result);
  return out;
}

// The cut surface the charts make side by side: per vertex its position, chart (-1: not mapped, so not packed) and
// working vertex; the faces over its vertices, in the working surface's order.
struct CutArrays {
  RowMatrixX3d positions;
  RowMatrixX3i faces;
  VectorXi vertex_chart;
  std::vector<int> origin;
};

CutArrays cut_arrays(const ChartSet& cs, const MappedCharts& mapped, int mw) {
  const Eigen::Index cut_n = mapped.uv.rows();
  CutArrays cut;
  cut.positions.resize(cut_n, 3);
  cut.faces.resize(mw, 3);
  cut.vertex_chart.resize(cut_n);
  cut.origin.resize(static_cast<size_t>(cut_n));
  for (int i = 0; i < cs.count(); ++i) {
    const Chart& c = cs.charts[i];
    const int first = mapped.first_vertex[i];
    cut.positions.middleRows(first, c.V.rows()) = c.V;
    cut.vertex_chart.segment(first, c.V.rows()).setConstant(mapped.mapped[i] ? i : -1);
    for (size_t v = 0; v < c.work_vertex.size(); ++v) cut.origin[first + v] = c.work_vertex[v];
    for (Eigen::Index f = 0; f < c.F.rows(); ++f)
      cut.faces.row(c.cut_face[static_cast<size_t>(f)]) = c.F.row(f).array() + first;
  }
  return cut;
}

// 4. Packs the mapped charts (options.pack), then measures everything together: result.metrics, with the charts'
//    overlaps summed. Returns per working face its measured chart (-1: a cone face, or its chart is unmapped).
VectorXi pack_and_measure(const WorkingSurface& w, const ChartSet& cs, const CutArrays& cut,
                          const UnwrapOptions& options, MappedCharts& mapped, UnwrapResult& result) {
  if (options.pack)
    result.packing_efficiency = pack_charts(mapped.uv, cut.faces.topRows(w.m), cut.vertex_chart, options.margin);
  VectorXi face_chart = VectorXi::Constant(w.face_count(), -1);
  for (int f = 0; f < w.m; ++f) face_chart[f] = mapped.mapped[cs.face_chart[f]] ? cs.face_chart[f] : -1;
  result.metrics = uv_metrics(cut.positions, cut.faces, corner_uv(cut.faces, mapped.uv), face_chart, false);
  // each chart's flips as stored, packed (a map that is not bijective can gain or lose one to the packing's rounding)
  const std::vector<std::int64_t>& flipped = result.metrics.flipped_per_chart;
  for (ChartReport& r : result.charts)
    if (r.index >= 0 && r.index < static_cast<int>(flipped.size())) r.metrics.flipped = flipped[r.index];
  for (const ChartReport& r : result.charts) {
    result.metrics.overlaps += r.metrics.overlaps;
    result.metrics.overlaps_capped = result.metrics.overlaps_capped || r.metrics.overlaps_capped;
  }
  return face_chart;
}

// 5. The UVs and charts per input triangle. A triangle the repair dropped takes the corner UVs of a kept triangle on
//    the same three vertices (the one it duplicates), else, per corner, a UV of its vertex if it has one.
void write_input_uvs(const Mesh& mesh, const Eigen::Ref<const RowMatrixX3i>& input_faces, const CutArrays& cut,
                     const RowMatrixX2d& uv, const VectorXi& face_chart, UnwrapResult& result) {
  const ManifoldSurface& s = mesh.surface;
  const int m = mesh.face_count();
  const Eigen::Index input_m = input_faces.rows();
  result.uv = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>::Zero(input_m, 6);
  result.chart = VectorXi::Constant(input_m, -1);
  std::vector<int> some_copy(static_cast<size_t>(mesh.input_vertex_count), -1);  // input vertex -> a cut vertex
  for (int f = 0; f < m; ++f) {
    const int t = s.face_origin[f];
    const bool flip = s.face_flipped[f] != 0;
    result.chart[t] = face_chart[f];
    for (int k = 0; k < 3; ++k) {
      const int corner = flip ? (3 - k) % 3 : k;  // a flipped face swaps corners 1 and 2
      const int v = cut.faces(f, k);
      result.uv(t, 2 * corner) = uv(v, 0);
      result.uv(t, 2 * corner + 1) = uv(v, 1);
      int& copy = some_copy[s.vertex_origin[cut.origin[v]]];
      if (copy < 0) copy = v;
    }
  }
  std::vector<char> kept(static_cast<size_t>(input_m), 0);
  for (int f = 0; f < m; ++f) kept[s.face_origin[f]] = 1;
  const auto sorted = [&](Eigen::Index t) {
    std::array<int, 3> key{input_faces(t, 0), input_faces(t, 1), input_faces(t, 2)};
    std::sort(key.begin(), key.end());
    return key;
  };
  std::map<std::array<int, 3>, Eigen::Index> kept_on;  // three vertices -> a kept triangle on them
  if (static_cast<Eigen::Index>(m) < input_m)
    for (Eigen::Index t = 0; t < input_m; ++t)
      if (kept[t]) kept_on.emplace(sorted(t), t);
  for (Eigen::Index t = 0; t < input_m; ++t) {
    if (kept[t]) continue;
    const auto twin = kept_on.find(sorted(t));
    if (twin != kept_on.end()) {
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
          if (input_faces(twin->second, j) == input_faces(t, k))
            result.uv(t, 2 * k) = result.uv(twin->second, 2 * j),
                             result.uv(t, 2 * k + 1) = result.uv(twin->second, 2 * j + 1);
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int v = input_faces(t, k);
      const int copy = v >= 0 && v < mesh.input_vertex_count ? some_copy[v] : -1;
      if (copy >= 0) result.uv(t, 2 * k) = uv(copy, 0), result.uv(t, 2 * k + 1) = uv(copy, 1);
    }
  }
}

// Edges the repair cut open (orientation conflicts of a non-orientable component, split non-manifold edges) are
// boundary edges of the surface twice over: the UVs are split along them too, so they are seams as well. Adds them to
// `all` and `repaired` (input vertex pairs) and returns their length.
double repair_seams(const ManifoldSurface& s, const SurfaceGraph& graph, std::set<std::array<int, 2>>& all,
                    std::set<std::array<int, 2>>& repaired) {
  double length = 0.0;
  std::map<std::array<int, 2>, int> boundary_copies;
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (!graph.is_boundary(e)) continue;
    int a = s.vertex_origin[graph.edge_vertices[e][0]], b = s.vertex_origin[graph.edge_vertices[e][1]];
    if (a > b) std::swap(a, b);
    if (++boundary_copies[{a, b}] == 2) {
      all.insert({a, b});
      repaired.insert({a, b});
      length += graph.edge_length[e];
    }
  }
  return length;
}

// The seams as input vertex pairs (all, the handle cut's, the repair's, the cones') and their length relative to the
// surface's size (needs result.metrics.area in the normalised frame).
void collect_seams(const Mesh& mesh, const SurfaceGraph& graph, const WorkingSurface& w, const SeamFlags& flags,
                   UnwrapResult& result) {
  const ManifoldSurface& s = mesh.surface;
  const SurfaceGraph& wgraph = w.graph();
  std::set<std::array<int, 2>> all, extra, repaired, coned;
  double length = 0.0;
  for (int e = 0; e < wgraph.edge_count(); ++e) {
    if (!flags.seam[e]) continue;
    const int va = wgraph.edge_vertices[e][0], vb = wgraph.edge_vertices[e][1];
    if (va >= w.n || vb >= w.n) continue;  // an edge to a cone apex (never a seam: cone faces share one polygon)
    const int real = find_edge(graph, va, vb);
    if (real < 0 || graph.is_boundary(real)) continue;  // along a kept hole: the mesh's own boundary, not a seam
    int a = s.vertex_origin[va], b = s.vertex_origin[vb];
    if (a > b) std::swap(a, b);
    all.insert({a, b});
    if (flags.added[e]) extra.insert({a, b});
    if (flags.cone[e]) coned.insert({a, b});
    if (!wgraph.is_boundary(e)) length += wgraph.edge_length[e];
  }
  length += repair_seams(s, graph, all, repaired);
  result.seams.assign(all.begin(), all.end());
  result.added_seams.assign(extra.begin(), extra.end());
  result.repair_seams.assign(repaired.begin(), repaired.end());
  result.cone_seams.assign(coned.begin(), coned.end());
  result.seam_length = result.metrics.area > 0.0 ? length / std::sqrt(result.metrics.area) : 0.0;
}

}  // namespace

UnwrapResult unwrap(const Mesh& mesh, const Eigen::Ref<const RowMatrixX3i>& input_faces, const UnwrapOptions& options,
                    const std::vector<std::array<int, 2>>* seams, const VectorXi* tri_polygon) {
  check_options(options, input_faces.rows(), tri_polygon, mesh.vertex_count());
  UnwrapResult result;
  Stopwatch clock(result.findings.timings);
  const SurfaceGraph graph = build_surface_graph(mesh.positions, mesh.surface.faces);
  report_progress(options.progress, 0.0, "cutting");

  // 0. The working surface: the mesh, with holes closed by virtual cones (automatic seams).
  const WorkingSurface w = working_surface(mesh, graph, options, seams != nullptr, tri_polygon);
  clock.lap("fill holes");

  // 1. Seams: the user's, then handle cuts wherever a chart is not yet a disk; 2. the charts they make.
  SeamFlags flags;
  ChartSet cs = chart_set(cut_into_disks(mesh, w, options, seams, flags, result, clock));
  clock.lap("charts");

  // 2b. Distortion cones in the disk charts, for the methods with a free boundary: with automatic seams and on top of
  //     the user's (e.g. Cut Handles'); max_cones = 0 keeps the charts exactly as the seams make them.
  const bool free_boundary = options.method == UnwrapMethod::automatic || options.method == UnwrapMethod::conformal ||
                             options.method == UnwrapMethod::boundary_first;
  if (free_boundary && options.cones.max_cones > 0) add_cones(w, options, cs, flags, clock);

  // 3. Map every chart.
  MappedCharts mapped = map_charts(w, cs, options, flags, mesh.surface, result);
  clock.lap("map");

  // 4. Pack, then measure everything together.
  const CutArrays cut = cut_arrays(cs, mapped, w.face_count());
  report_progress(options.progress, 0.96, "packing");
  const VectorXi face_chart = pack_and_measure(w, cs, cut, options, mapped, result);
  clock.lap("pack and measure");
  // Unpacked charts keep UV area = 3D area in the input's units (the maps were made in the normalised frame).
  if (!options.pack) {
    mapped.uv *= mesh.frame.half_diagonal;
    mapped.uv *= 2.0;
    if (!mapped.uv.allFinite())
      throw std::invalid_argument(
          "unpacked UVs keep the mesh's 3D size, which is beyond float64's range for this mesh; pack the charts");
  }

  // 5. Back to the user's triangles and vertices.
  write_input_uvs(mesh, input_faces, cut, mapped.uv, face_chart, result);
  collect_seams(mesh, graph, w, flags, result);
  // Areas were measured in the mesh's normalised frame: reported in the input's units.
  result.metrics.area = mesh.frame.area(result.metrics.area);
  for (ChartReport& r : result.charts) r.metrics.area = mesh.frame.area(r.metrics.area);
  // Last guard: every stage above keeps UVs finite; a non-finite one is a defect and is never returned.
  for (Eigen::Index t = 0; t < input_faces.rows(); ++t)
    if (!result.uv.row(t).allFinite())
      throw std::logic_error("internal error: unwrap computed a non-finite UV for input triangle " + std::to_string(t) +
                             " (chart " + std::to_string(result.chart[t]) + ")");
  clock.lap("output");
  report_progress(options.progress, 1.0, "done");
  return result;
}

}  // namespace genusmap
