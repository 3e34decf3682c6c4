#include "genusmap/uv/unwrap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/cut_open.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/geometry/triangle_kernels.h"
#include "genusmap/mesh/build_mesh.h"
#include "genusmap/mesh/validate_mesh.h"
#include "genusmap/topology/graph_components.h"
#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/conformal_map.h"
#include "genusmap/uv/distortion_cones.h"
#include "genusmap/uv/fixed_boundary_map.h"
#include "genusmap/uv/pack_charts.h"
#include "genusmap/uv/symmetric_dirichlet.h"
#include "genusmap/uv/uv_overlaps.h"

namespace genusmap {

namespace {

// One chart of the cut working surface as its own arrays. Cutting keeps the faces in order, so a chart's faces are
// working faces; its vertices are copies of working vertices (a seam vertex has one copy per side).
struct Chart {
  RowMatrixX3d V;
  RowMatrixX3i F;
  std::vector<int> work_vertex;  // per local vertex: the working surface's vertex
  std::vector<int> cut_face;     // per local face: the working (and cut) face
};

int count_flips(const Eigen::Ref<const RowMatrixX3i>& F, const RowMatrixX2d& uv) {
  int flips = 0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (!(doubled_signed_area(uv.row(F(t, 0)), uv.row(F(t, 1)), uv.row(F(t, 2))) > 0.0)) ++flips;
  }
  return flips;
}

// Scales a chart's map so its UV area is its 3D area and centres it at the origin.
void normalise(const Chart& c, RowMatrixX2d& uv) {
  double a3 = 0.0, a2 = 0.0;
  for (Eigen::Index t = 0; t < c.F.rows(); ++t) {
    a3 += triangle_area(c.V.row(c.F(t, 0)), c.V.row(c.F(t, 1)), c.V.row(c.F(t, 2)));
    a2 += 0.5 * std::abs(doubled_signed_area(uv.row(c.F(t, 0)), uv.row(c.F(t, 1)), uv.row(c.F(t, 2))));
  }
  const Eigen::RowVector2d centre = uv.colwise().mean();
  const double s = a2 > 0.0 && a3 > 0.0 ? std::sqrt(a3 / a2) : 1.0;
  uv = ((uv.rowwise() - centre) * s).eval();
}

// The map scaled so its UV area is the chart's 3D area (the symmetric Dirichlet energy is not scale invariant).
RowMatrixX2d scaled_to_area(const Chart& c, const RowMatrixX2d& uv) {
  RowMatrixX2d out = uv;
  normalise(c, out);
  return out;
}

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

// The conformal start of the automatic method: boundary first flattening with exact cotangent weights, or, where
// obtuse triangles make that flip, with weights clamped positive, each with the area-balanced boundary scale of
// `balance_steps` conjugate-gradient steps (then half of it, then none); kept only if verified bijective (no flipped
// triangle and a simple boundary polygon, so degree 1 everywhere). Empty if none is. `name` says which.
RowMatrixX2d bijective_conformal_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, int balance_steps,
                                       std::string* name = nullptr, const std::vector<int>& vertex_rank = {}) {
  constexpr double kClamp = 1e-2;  // of the mean weight: enough to undo the flips seen on low-poly meshes (suzanne)
  for (double clamp : {0.0, kClamp}) {
    std::unique_ptr<BoundaryFirstFlattening> bff;
    try {
      bff = std::make_unique<BoundaryFirstFlattening>(V, F, graph, loop, clamp, vertex_rank);
    } catch (const std::runtime_error&) {
      continue;
    }
    // The area-balanced boundary scale lowers the distortion; where it folds the map (a steep scale change along
    // the boundary), half of it, then BFF's own u_B = 0, are tried: each costs two solves, no factorization.
    const Eigen::VectorXd g = bff->area_balanced_scale(balance_steps);
    const bool balanced = !g.isZero(0.0);
    for (double share : {1.0, 0.5, 0.0}) {
      if (share > 0.0 && !balanced) continue;
      RowMatrixX2d uv;
      try {
        uv = bff->flatten(share * g);
      } catch (const std::runtime_error&) {
        continue;
      }
      if (is_bijective_disk_map(F, uv, loop)) {
        if (name) {
          *name = clamp > 0.0 ? "bff with clamped weights" : "bff";
          if (share == 1.0)
            *name += ", area-balanced boundary";
          else if (share > 0.0)
            *name += ", half-balanced boundary";
        }
        return uv;
      }
    }
  }
  return {};
}

// A chart's conformal map computed ahead (when its cones were checked), per chart vertex.
struct ConformalStart {
  RowMatrixX2d uv;
  std::string name;
};

// Maps one disk chart. Returns the UVs and fills the report's method, iterations and note.
RowMatrixX2d map_chart(const Chart& c, const SurfaceGraph& graph, const std::vector<int>& loop,
                       const UnwrapOptions& options, const ConformalStart& known, double progress_from,
                       double progress_to, ChartReport& report, std::vector<StageTime>& timings) {
  // the map already computed for the chart (while its cones were checked), if any
  static const RowMatrixX2d none;
  const RowMatrixX2d& known_uv = known.uv.rows() == c.V.rows() ? known.uv : none;
  auto fixed = [&](InteriorWeights w, BoundaryShape shape) {
    const RowMatrixX2d boundary = map_boundary(c.V, loop, shape, options.spacing);
    return fixed_boundary_map(c.V, c.F, graph, loop, boundary, w);
  };
  switch (options.method) {
    case UnwrapMethod::tutte:
      report.method = "tutte";
      return fixed(InteriorWeights::uniform, options.boundary);
    case UnwrapMethod::mean_value:
      report.method = "mvc";
      return fixed(InteriorWeights::mean_value, options.boundary);
    case UnwrapMethod::harmonic:
      report.method = "harmonic";
      return fixed(InteriorWeights::cotan, options.boundary);
    case UnwrapMethod::conformal:
      report.method = "conformal";
      return known_uv.rows() > 0 ? known_uv : conformal_map(c.V, c.F, graph, loop);
    case UnwrapMethod::boundary_first:
      report.method = "bff";
      return known_uv.rows() > 0 ? known_uv : boundary_first_flattening(c.V, c.F, graph, loop);
    case UnwrapMethod::automatic:
      break;
  }
  // Automatic: a bijective start (positive-weight map onto a circle, which is strictly convex), then the flip-free
  // refinement. In floating point a very compressed start can still hold a zero-area triangle; then the next
  // weights are tried (uniform weights compress least).
  // Candidate starts, all verified bijective: the conformal map that keeps the boundary's lengths (BFF), when it has
  // no flipped triangle and a simple boundary polygon (then it has degree 1 everywhere), and the positive-weight maps
  // onto a circle, bijective by Tutte's theorem (in floating point a very compressed one can still hold a
  // zero-area triangle; then the next weights are tried). The one with the lower energy is refined: BFF is often
  // near the optimum, the circle maps are better when many holes were linked into one long boundary.
  RowMatrixX2d start;
  std::string start_name;
  int start_flips = -1;
  double start_energy = std::numeric_limits<double>::infinity();
  if (options.start_from_conformal) {
    RowMatrixX2d candidate = known_uv;
    start_name = known.name;
    if (candidate.rows() == 0)
      candidate = bijective_conformal_start(c.V, c.F, graph, loop, options.balance_steps, &start_name);
    if (candidate.rows() > 0) {
      start_energy = symmetric_dirichlet_energy(c.V, c.F, scaled_to_area(c, candidate));
      start = std::move(candidate);
      start_flips = 0;
    }
  }
  // A refinement that ends far from isometric (its boundary jammed against itself, e.g. many holes linked into one
  // long boundary) is tried again from the other start; the lower energy wins. A conformal start already below that
  // needs no circle map at all: the refinement only lowers the energy.
  constexpr double kPoorEnergy = 20.0;  // symmetric Dirichlet is 4 for an isometry
  const bool want_circle = start_flips < 0 || start_energy > kPoorEnergy;
  // Of the circle maps the flip-free one with the lowest energy (clamped cotangent weights can compress a region of
  // long thin triangles a billion times more than uniform weights do), else the one with the fewest flips.
  RowMatrixX2d circle;
  std::string circle_name;
  int circle_flips = -1;
  double circle_energy = std::numeric_limits<double>::infinity();
  for (InteriorWeights w : {InteriorWeights::cotan, InteriorWeights::mean_value, InteriorWeights::uniform}) {
    if (!want_circle) break;
    RowMatrixX2d candidate = fixed(w, BoundaryShape::circle);
    const int flips = count_flips(c.F, candidate);
    const double energy = flips == 0 ? symmetric_dirichlet_energy(c.V, c.F, scaled_to_area(c, candidate))
                                     : std::numeric_limits<double>::infinity();
    if (circle_flips < 0 || flips < circle_flips || (flips == 0 && energy < circle_energy)) {
      circle_flips = flips;
      circle_energy = energy;
      circle = std::move(candidate);
      circle_name = w == InteriorWeights::cotan ? "harmonic" : w == InteriorWeights::mean_value ? "mvc" : "tutte";
    }
  }
  // Refine from the start with the lower energy; the other one is kept as a second chance (below).
  RowMatrixX2d second;
  std::string second_name;
  if (circle_flips == 0) {
    if (start_flips < 0 || circle_energy < start_energy) {
      std::swap(start, circle);
      std::swap(start_name, circle_name);
      start_flips = 0;
    }
    second = std::move(circle);
    second_name = std::move(circle_name);
  } else if (start_flips < 0) {
    report.method = circle_name;
    report.note = "every bijective start map has " + std::to_string(circle_flips) +
                  " numerically collapsed triangle(s); the refinement needs a flip-free start, so the " + circle_name +
                  " map is kept";
    return circle;
  }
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
  if (r.energy > kPoorEnergy && second.rows() == start.rows() && second_name != start_name) {
    RefineResult other = refine_symmetric_dirichlet(c.V, c.F, graph, loop, second, refine);
    timings.insert(timings.end(), other.timings.begin(), other.timings.end());
    const int total = r.iterations + other.iterations;
    if (other.energy < r.energy) {
      r = std::move(other);
      start_name = second_name;
    }
    r.iterations = total;
  }
  report.method = r.iterations == 0 && r.stop == "target reached"
                      ? start_name + " (within the target energy, not refined)"
                      : "symmetric-dirichlet from " + start_name;
  report.iterations = r.iterations;
  report.initial_energy = r.initial_energy;
  if (r.stop == "the proxy solve failed") report.note = "refinement stopped: " + r.stop;
  return r.uv;
}

}  // namespace

UnwrapResult unwrap(const Mesh& mesh, const Eigen::Ref<const RowMatrixX3i>& input_faces, const UnwrapOptions& options,
                    const std::vector<std::array<int, 2>>* seams, const VectorXi* tri_polygon) {
  if (options.iterations < 0) throw std::invalid_argument("iterations must be >= 0");
  if (options.balance_steps < 0) throw std::invalid_argument("balance_steps must be >= 0");
  if (!(options.target_energy >= 0.0)) throw std::invalid_argument("target_energy must be >= 0");
  if (!(options.margin >= 0.0 && options.margin < 0.25)) throw std::invalid_argument("margin must be in [0, 0.25)");
  if (tri_polygon && tri_polygon->size() != input_faces.rows())
    throw std::invalid_argument("tri_polygon needs one entry per triangle");
  UnwrapResult result;
  Stopwatch clock(result.findings.timings);
  const ManifoldSurface& s = mesh.surface;
  const SurfaceGraph graph = build_surface_graph(mesh.positions, s.faces);
  VectorXi face_polygon;
  if (tri_polygon) {
    face_polygon.resize(mesh.face_count());
    for (int f = 0; f < mesh.face_count(); ++f) face_polygon[f] = (*tri_polygon)[s.face_origin[f]];
  }
  report_progress(options.progress, 0.0, "cutting");
  const int m = mesh.face_count();
  const int n = mesh.vertex_count();

  // 0. The working surface. With automatic seams, every hole but the longest of its component is closed by a virtual
  //    cone (a new vertex at the hole's centroid), for the cut and the map only: the cut then needs no seam to reach
  //    those holes, the map keeps them inside the chart, and the cone triangles, kept flip-free like all others, stop
  //    a hole from folding over the rest. Faces 0..m-1 and vertices 0..n-1 of the working surface are the mesh's.
  RowMatrixX3d WV = mesh.positions;
  RowMatrixX3i WF = s.faces;
  int filled_holes = 0;
  if (!seams && options.fill_holes) {
    const std::vector<std::vector<int>> holes = boundary_loops(graph);
    std::vector<int> longest(static_cast<size_t>(s.component_count()), -1);
    std::vector<double> length(holes.size(), 0.0);
    std::vector<int> component(holes.size(), -1);
    for (size_t h = 0; h < holes.size(); ++h) {
      const std::vector<int>& loop = holes[h];
      for (size_t i = 0; i < loop.size(); ++i)
        length[h] += (WV.row(loop[(i + 1) % loop.size()]) - WV.row(loop[i])).norm();
      const int e = find_edge(graph, loop[0], loop[1 % loop.size()]);
      const int f = e < 0 ? -1 : std::max(graph.edge_faces[e][0], graph.edge_faces[e][1]);
      component[h] = f < 0 ? -1 : s.face_component[f];
      if (component[h] >= 0 && (longest[component[h]] < 0 || length[h] > length[longest[component[h]]]))
        longest[component[h]] = static_cast<int>(h);
    }
    std::vector<std::vector<int>> capped;
    for (size_t h = 0; h < holes.size(); ++h)
      if (component[h] >= 0 && longest[component[h]] != static_cast<int>(h) && holes[h].size() >= 3)
        capped.push_back(holes[h]);
    filled_holes = static_cast<int>(capped.size());
    if (filled_holes > 0) {
      FilledSurface filled = cap_holes(WV, WF, capped);
      WV = std::move(filled.positions);
      WF = std::move(filled.faces);
    }
  }
  const int mw = static_cast<int>(WF.rows());
  SurfaceGraph filled_graph;
  if (filled_holes > 0) filled_graph = build_surface_graph(WV, WF);
  const SurfaceGraph& wgraph = filled_holes > 0 ? filled_graph : graph;
  // polygon of each working face: the user's polygons, and one per cone, so no seam runs between two cone faces
  // (through an apex)
  VectorXi work_polygon;
  if (tri_polygon || filled_holes > 0) {
    work_polygon.resize(mw);
    int next = 0;
    for (int f = 0; f < m; ++f) {
      work_polygon[f] = tri_polygon ? face_polygon[f] : f;
      next = std::max(next, work_polygon[f] + 1);
    }
    for (int f = m; f < mw; ++f) {
      const int apex = WF(f, 2);
      work_polygon[f] = next + (apex - n);
    }
  }
  clock.lap("fill holes");

  // 1. Seams: the user's, then handle cuts wherever a chart is not yet a disk.
  std::vector<char> seam =
      seams ? seam_flags(graph, s.vertex_origin, *seams) : std::vector<char>(wgraph.edge_count(), 0);
  std::vector<char> added(static_cast<size_t>(wgraph.edge_count()), 0);
  // The charts the seams so far make: if any is not a disk, the handle cut works on them (as a Mesh) and the surface
  // is cut again with its seams too; otherwise they are the charts. Without any seam yet the working surface is its
  // own chart set: its graph answers, and it is cut open only once, after the handle cut.
  const bool any_seam = std::find(seam.begin(), seam.end(), 1) != seam.end();
  CutMesh cut;
  SurfaceGraph cut_graph;
  auto open = [&]() {
    cut = cut_open(WV, WF, wgraph, seam, /*analyse=*/false);
    cut_graph = build_surface_graph(cut.positions, cut.faces);
  };
  if (any_seam) open();
  const bool all_disks = graph_components(any_seam ? cut_graph : wgraph).all_disks();
  clock.lap("cut open");
  if (!all_disks) {
    // The charts as a Mesh for the handle cut: the mesh itself (no seams, no filled holes: already built), else
    // built from the working surface (no seams) or from its cut.
    const bool the_mesh = !any_seam && filled_holes == 0;
    Mesh rebuilt;
    if (!the_mesh) {
      MeshBuildOptions build;
      build.halfedge = false;
      rebuilt = any_seam ? build_mesh(cut.positions, cut.faces, build) : build_mesh(WV, WF, build);
    }
    const Mesh& charts = the_mesh ? mesh : rebuilt;
    auto working_vertex = [&](int v) {  // a vertex of `charts` -> the working surface's
      if (the_mesh) return v;
      const int built = charts.surface.vertex_origin[v];
      return any_seam ? static_cast<int>(cut.vertex_origin[built]) : built;
    };
    VectorXi chart_polygon;
    if (work_polygon.size() > 0) {
      chart_polygon.resize(charts.face_count());
      for (int f = 0; f < charts.face_count(); ++f)
        chart_polygon[f] = work_polygon[the_mesh ? f : charts.surface.face_origin[f]];
    }
    clock.lap("cut open");
    CutResult handle_cut = cut_handles(charts, options.cut, work_polygon.size() > 0 ? &chart_polygon : nullptr);
    for (const auto& [a, b] : handle_cut.seams) {
      const int ma = working_vertex(a), mb = working_vertex(b);
      const int e = find_edge(wgraph, ma, mb);
      if (e < 0) throw std::logic_error("a handle cut seam is not an edge of the mesh");
      if (!seam[e]) added[e] = 1;
      seam[e] = 1;
    }
    result.cut = handle_cut.components;
    result.findings.warnings.insert(result.findings.warnings.end(), handle_cut.findings.warnings.begin(),
                                    handle_cut.findings.warnings.end());
    for (const StageTime& t : handle_cut.findings.timings)
      result.findings.timings.push_back({"cut: " + t.stage, t.seconds});
    clock.restart();
    open();
    clock.lap("cut open");
  } else if (!any_seam) {
    open();
    clock.lap("cut open");
  }

  // 2. Charts: face components of the cut working surface.
  std::vector<int> face_chart;
  std::vector<Chart> charts = make_charts(cut, cut_graph, face_chart);
  const int chart_count = static_cast<int>(charts.size());
  // Each chart's graph and boundary loops, built once. A chart that is the whole cut surface has its numbering (both
  // number vertices by first use, face by face): the cut's graph is its graph.
  std::vector<SurfaceGraph> chart_graph(static_cast<size_t>(chart_count));
  std::vector<std::vector<std::vector<int>>> chart_loops(static_cast<size_t>(chart_count));
  std::vector<char> graph_known(static_cast<size_t>(chart_count), 0);
  if (chart_count == 1 && charts[0].F == cut.faces) {
    chart_graph[0] = std::move(cut_graph);
    chart_loops[0] = boundary_loops(chart_graph[0]);
    graph_known[0] = 1;
  }
  auto know_graph = [&](int i) {
    if (graph_known[i]) return;
    chart_graph[i] = build_surface_graph(charts[i].V, charts[i].F);
    chart_loops[i] = boundary_loops(chart_graph[i]);
    graph_known[i] = 1;
  };
  cut = CutMesh();  // the charts hold what the rest needs
  cut_graph = SurfaceGraph();
  clock.lap("charts");

  // 2b. Automatic seams: cones where a conformal map would stretch a disk chart most, cut to its boundary. A cut tree
  //     keeps a disk one disk, so the charts and their numbering stay; a coned chart is replaced by its own cut.
  std::vector<char> cone_seam(static_cast<size_t>(wgraph.edge_count()), 0);
  std::vector<int> chart_cones(static_cast<size_t>(chart_count), 0);
  std::vector<ConformalStart> chart_start(static_cast<size_t>(chart_count));
  const bool free_boundary = options.method == UnwrapMethod::automatic || options.method == UnwrapMethod::conformal ||
                             options.method == UnwrapMethod::boundary_first;
  if (!seams && free_boundary && options.cones.max_cones > 0) {
    report_progress(options.progress, 0.03, "cones");
    double faces_done = 0.0;
    for (int i = 0; i < chart_count; ++i) {
      const Chart& c = charts[i];
      constexpr Eigen::Index kReported = 1000;  // charts this large take long enough to report (and to cancel in)
      if (c.F.rows() >= kReported) report_progress(options.progress, 0.03 + 0.02 * faces_done / mw, "cones");
      faces_done += static_cast<double>(c.F.rows());
      know_graph(i);
      const SurfaceGraph& g = chart_graph[i];
      const std::vector<std::vector<int>>& loops = chart_loops[i];
      if (euler_characteristic(g) != 1 || loops.size() != 1 || zero_area_surface(c.V, c.F)) continue;
      auto working_edge = [&](int a, int b) { return find_edge(wgraph, c.work_vertex[a], c.work_vertex[b]); };
      // No seam through a cone apex, along a kept hole (a cone face) or across a polygon's diagonal.
      std::vector<char> blocked(static_cast<size_t>(g.edge_count()), 0);
      for (int e = 0; e < g.edge_count(); ++e) {
        const int we = working_edge(g.edge_vertices[e][0], g.edge_vertices[e][1]);
        const int f0 = wgraph.edge_faces[we][0], f1 = wgraph.edge_faces[we][1];
        blocked[e] = f0 >= m || f1 >= m ||
                     (work_polygon.size() > 0 && f0 >= 0 && f1 >= 0 && work_polygon[f0] == work_polygon[f1]);
      }
      // The cones are for the conformal map the chart starts from: they are kept only if that map of the cut chart
      // is verified bijective (no flipped triangle, a simple boundary); otherwise fewer are tried (the greedy cones
      // of a smaller budget are a prefix of these). Where none pass (long thin triangles, e.g. around kept holes),
      // the chart has no cone: the refinement would start from a circle map, which a long cut boundary squeezes.
      // The coned chart that passes, with its graph and loop: it replaces the chart.
      CutMesh coned;
      SurfaceGraph cg;
      std::vector<std::vector<int>> coned_loops;
      // rank: per chart vertex, the cone prediction's elimination order, which orders the cut chart's factorization.
      auto bijective_when_cut = [&](const std::vector<std::array<int, 2>>& cone_seams, const std::vector<int>& rank) {
        std::vector<char> local_seam(static_cast<size_t>(g.edge_count()), 0);
        for (const auto& [a, b] : cone_seams) local_seam[find_edge(g, a, b)] = 1;
        coned = cut_open(c.V, c.F, g, local_seam, /*analyse=*/false);
        cg = build_surface_graph(coned.positions, coned.faces);
        coned_loops = boundary_loops(cg);
        if (euler_characteristic(cg) != 1 || coned_loops.size() != 1)
          throw std::logic_error("cone seams did not leave a disk");
        RowMatrixX2d trial;
        std::string name = to_string(options.method);
        if (options.method == UnwrapMethod::automatic) {
          std::vector<int> coned_rank;
          if (rank.size() == static_cast<size_t>(c.V.rows())) {
            coned_rank.resize(static_cast<size_t>(coned.vertex_origin.size()));
            for (Eigen::Index v = 0; v < coned.vertex_origin.size(); ++v) coned_rank[v] = rank[coned.vertex_origin[v]];
          }
          trial = bijective_conformal_start(coned.positions, coned.faces, cg, coned_loops[0], options.balance_steps,
                                            &name, coned_rank);
          if (trial.rows() == 0) return false;
        } else {
          try {
            trial = options.method == UnwrapMethod::conformal
                        ? conformal_map(coned.positions, coned.faces, cg, coned_loops[0])
                        : boundary_first_flattening(coned.positions, coned.faces, cg, coned_loops[0]);
          } catch (const std::runtime_error&) {
            return false;
          }
          if (!is_bijective_disk_map(coned.faces, trial, coned_loops[0])) return false;
        }
        ConformalStart& start = chart_start[i];
        start.name = name;
        start.uv = std::move(trial);
        return true;
      };
      clock.lap("cones: setup");
      const ConePlacement placed = place_cones(c.V, c.F, g, loops[0], options.cones, blocked);
      clock.lap("cones: place");
      ConeJoin dc;
      for (size_t k = placed.cones.size(); k > 0; k /= 2) {
        dc = join_cones(g, loops[0], std::vector<int>(placed.cones.begin(), placed.cones.begin() + k), blocked);
        clock.lap("cones: join");
        const bool bijective = !dc.seams.empty() && bijective_when_cut(dc.seams, placed.elimination_rank);
        clock.lap("cones: map");
        if (bijective) break;
        dc = ConeJoin{};
      }
      for (const auto& [a, b] : dc.seams) {
        const int we = working_edge(a, b);
        if (we < 0 || seam[we]) throw std::logic_error("a cone seam is not a new edge of the mesh");
        seam[we] = 1;
        cone_seam[we] = 1;
      }
      chart_cones[i] = static_cast<int>(dc.cones.size());
      if (dc.seams.empty()) continue;
      // The chart becomes its cut along the cone seams (the same faces, in order; a seam vertex has two copies).
      Chart opened;
      opened.V = std::move(coned.positions);
      opened.F = std::move(coned.faces);
      opened.work_vertex.resize(static_cast<size_t>(coned.vertex_origin.size()));
      for (Eigen::Index v = 0; v < coned.vertex_origin.size(); ++v)
        opened.work_vertex[v] = c.work_vertex[coned.vertex_origin[v]];
      opened.cut_face = c.cut_face;
      charts[i] = std::move(opened);
      chart_graph[i] = std::move(cg);
      chart_loops[i] = std::move(coned_loops);
    }
    clock.lap("cones: setup");
  }

  // 3. Map every chart. The charts side by side are the cut surface the UVs live on: chart i's vertices are
  //    first_vertex[i] ... first_vertex[i + 1] - 1 of it.
  std::vector<int> first_vertex(static_cast<size_t>(chart_count) + 1, 0);
  for (int i = 0; i < chart_count; ++i) first_vertex[i + 1] = first_vertex[i] + static_cast<int>(charts[i].V.rows());
  const Eigen::Index cut_n = first_vertex[chart_count];
  RowMatrixX2d cut_uv = RowMatrixX2d::Zero(cut_n, 2);
  std::vector<char> chart_mapped(static_cast<size_t>(chart_count), 0);
  result.charts.resize(static_cast<size_t>(chart_count));
  double done = 0.0;
  for (int i = 0; i < chart_count; ++i) {
    const Chart& c = charts[i];
    ChartReport& report = result.charts[i];
    report.index = i;
    report.cones = chart_cones[i];
    VectorXi real(c.F.rows());  // metrics label: 0 for the mesh's faces, -1 for cone faces
    for (Eigen::Index f = 0; f < c.F.rows(); ++f) real[f] = c.cut_face[static_cast<size_t>(f)] < m ? 0 : -1;
    report.faces = static_cast<int>((real.array() == 0).count());
    const double from = 0.05 + 0.9 * done / mw, to = 0.05 + 0.9 * (done + c.F.rows()) / mw;
    done += static_cast<double>(c.F.rows());
    report_progress(options.progress, from, "mapping");
    know_graph(i);
    const SurfaceGraph& g = chart_graph[i];
    const std::vector<std::vector<int>>& loops = chart_loops[i];
    const int chi = euler_characteristic(g);
    report.disk = chi == 1 && loops.size() == 1;
    const int first_face = s.face_origin[c.cut_face[0]];  // cone faces come after the mesh's, so this is one of them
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
      result.findings.warnings.push_back({"chart_zero_area", report.faces, static_cast<std::int64_t>(first_face),
                                          "component " + std::to_string(s.face_component[c.cut_face[0]]) +
                                              " (input face(s) " + faces + ") has " + report.note});
      continue;
    }
    if (!report.disk) {
      report.method = "none";
      report.note = "not a disk after cutting (chi = " + std::to_string(chi) + ", " + std::to_string(loops.size()) +
                    " boundary loops): left unmapped";
      result.findings.warnings.push_back({"chart_not_disk", 1, static_cast<std::int64_t>(s.face_origin[c.cut_face[0]]),
                                          "chart " + std::to_string(i) + " (with input face " +
                                              std::to_string(s.face_origin[c.cut_face[0]]) + ") is " + report.note});
      continue;
    }
    std::vector<StageTime> refine_timings;
    RowMatrixX2d uv;
    try {
      uv = map_chart(c, g, loops[0], options, chart_start[i], from, to, report, refine_timings);
    } catch (const std::runtime_error& e) {  // a failed solve (not Cancelled, which is passed on)
      if (dynamic_cast<const Cancelled*>(&e)) throw;
      report.note = std::string("the ") + to_string(options.method) + " map failed (" + e.what() +
                    "); the uniform-weight map onto a circle is used";
      report.method = "tutte";
      report.iterations = 0;
      const RowMatrixX2d circle = map_boundary(c.V, loops[0], BoundaryShape::circle, BoundarySpacing::arc_length);
      uv = fixed_boundary_map(c.V, c.F, g, loops[0], circle, InteriorWeights::uniform);
      result.findings.warnings.push_back({"chart_map_failed", 1,
                                          static_cast<std::int64_t>(s.face_origin[c.cut_face[0]]),
                                          "chart " + std::to_string(i) + ": " + report.note});
    }
    if (!uv.allFinite()) {
      // Never pass on a non-finite UV: the uniform-weight map onto a circle (a convex combination of finite boundary
      // points) is the fallback; if even that fails the chart is left unmapped.
      const RowMatrixX2d circle = map_boundary(c.V, loops[0], BoundaryShape::circle, BoundarySpacing::arc_length);
      try {
        uv = fixed_boundary_map(c.V, c.F, g, loops[0], circle, InteriorWeights::uniform);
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
      result.findings.warnings.push_back({"chart_map_failed", 1, static_cast<std::int64_t>(first_face),
                                          "chart " + std::to_string(i) + ": " + report.note});
      if (!finite) continue;
    }
    for (const StageTime& t : refine_timings) {
      auto it = std::find_if(result.findings.timings.begin(), result.findings.timings.end(),
                             [&](const StageTime& x) { return x.stage == t.stage; });
      if (it == result.findings.timings.end())
        result.findings.timings.push_back(t);
      else
        it->seconds += t.seconds;
    }
    normalise(c, uv);
    const CornerUV chart_corners = corner_uv(c.F, uv);
    report.metrics = uv_metrics(c.V, c.F, chart_corners, real, /*overlaps=*/false);
    // No two triangles overlap when the map is proven bijective (cone faces included; is_bijective_disk_map);
    // otherwise every candidate pair is tested.
    if (!is_bijective_disk_map(c.F, uv, loops[0])) {
      const OverlapCount o = count_uv_overlaps(chart_corners, real);
      report.metrics.overlaps = o.pairs;
      report.metrics.overlaps_capped = o.capped;
    }
    if (report.metrics.flipped > 0 || report.metrics.overlaps > 0) {  // only the non-bijective methods get here
      const std::string what = std::to_string(report.metrics.flipped) + " flipped triangle(s) and " +
                               std::to_string(report.metrics.overlaps) + " overlapping triangle pair(s)";
      if (report.note.empty()) report.note = "the " + report.method + " map is not bijective: " + what;
      result.findings.warnings.push_back({"chart_not_bijective", report.metrics.flipped + report.metrics.overlaps,
                                          static_cast<std::int64_t>(s.face_origin[c.cut_face[0]]),
                                          "chart " + std::to_string(i) + " (" + report.method + "): " + what +
                                              "; the auto, tutte, mvc and harmonic methods are bijective"});
    }
    cut_uv.middleRows(first_vertex[i], c.V.rows()) = uv;
    chart_mapped[i] = 1;
  }
  clock.lap("map");

  // The cut surface: per vertex its position, chart and working vertex; the faces over its vertices, in the
  // working surface's order.
  RowMatrixX3d cut_positions(cut_n, 3);
  RowMatrixX3i cut_faces(mw, 3);
  VectorXi vertex_chart(cut_n);
  std::vector<int> cut_origin(static_cast<size_t>(cut_n));
  for (int i = 0; i < chart_count; ++i) {
    const Chart& c = charts[i];
    const int first = first_vertex[i];
    cut_positions.middleRows(first, c.V.rows()) = c.V;
    vertex_chart.segment(first, c.V.rows()).setConstant(chart_mapped[i] ? i : -1);  // -1: not packed
    for (size_t v = 0; v < c.work_vertex.size(); ++v) cut_origin[first + v] = c.work_vertex[v];
    for (Eigen::Index f = 0; f < c.F.rows(); ++f)
      cut_faces.row(c.cut_face[static_cast<size_t>(f)]) = c.F.row(f).array() + first;
  }

  // 4. Pack, then measure everything together.
  report_progress(options.progress, 0.96, "packing");
  if (options.pack) result.packing_efficiency = pack_charts(cut_uv, cut_faces.topRows(m), vertex_chart, options.margin);
  VectorXi cut_face_chart = VectorXi::Constant(mw, -1);  // cone faces are not measured
  for (int f = 0; f < m; ++f) cut_face_chart[f] = chart_mapped[face_chart[f]] ? face_chart[f] : -1;
  result.metrics = uv_metrics(cut_positions, cut_faces, corner_uv(cut_faces, cut_uv), cut_face_chart, false);
  for (const ChartReport& r : result.charts) {
    result.metrics.overlaps += r.metrics.overlaps;
    result.metrics.overlaps_capped = result.metrics.overlaps_capped || r.metrics.overlaps_capped;
  }
  clock.lap("pack and measure");

  // Unpacked charts keep UV area = 3D area in the input's units (the maps were made in the normalised frame).
  if (!options.pack) {
    cut_uv *= mesh.frame.half_diagonal;
    cut_uv *= 2.0;
    if (!cut_uv.allFinite())
      throw std::invalid_argument(
          "unpacked UVs keep the mesh's 3D size, which is beyond float64's range for this mesh; pack the charts");
  }

  // 5. Back to the user's triangles and vertices.
  const Eigen::Index input_m = input_faces.rows();
  result.uv = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>::Zero(input_m, 6);
  result.chart = VectorXi::Constant(input_m, -1);
  std::vector<int> some_copy(static_cast<size_t>(mesh.input_vertex_count), -1);  // input vertex -> a cut vertex
  for (int f = 0; f < m; ++f) {
    const int t = s.face_origin[f];
    const bool flip = s.face_flipped[f] != 0;
    result.chart[t] = cut_face_chart[f];
    for (int k = 0; k < 3; ++k) {
      const int corner = flip ? (3 - k) % 3 : k;  // a flipped face swaps corners 1 and 2
      const int v = cut_faces(f, k);
      result.uv(t, 2 * corner) = cut_uv(v, 0);
      result.uv(t, 2 * corner + 1) = cut_uv(v, 1);
      int& copy = some_copy[s.vertex_origin[cut_origin[v]]];
      if (copy < 0) copy = v;
    }
  }
  std::vector<char> kept(static_cast<size_t>(input_m), 0);
  for (int f = 0; f < m; ++f) kept[s.face_origin[f]] = 1;
  for (Eigen::Index t = 0; t < input_m; ++t) {
    if (kept[t]) continue;
    for (int k = 0; k < 3; ++k) {  // a dropped triangle: its corners take a UV of their vertex, if it has one
      const int v = input_faces(t, k);
      const int copy = v >= 0 && v < mesh.input_vertex_count ? some_copy[v] : -1;
      if (copy >= 0) result.uv(t, 2 * k) = cut_uv(copy, 0), result.uv(t, 2 * k + 1) = cut_uv(copy, 1);
    }
  }
  std::set<std::array<int, 2>> all, extra, repaired, coned;
  double length = 0.0;
  for (int e = 0; e < wgraph.edge_count(); ++e) {
    if (!seam[e]) continue;
    const int va = wgraph.edge_vertices[e][0], vb = wgraph.edge_vertices[e][1];
    if (va >= n || vb >= n) continue;  // an edge to a cone apex (never a seam: cone faces share one polygon)
    const int real = find_edge(graph, va, vb);
    if (real < 0 || graph.is_boundary(real)) continue;  // along a kept hole: the mesh's own boundary, not a seam
    int a = s.vertex_origin[va], b = s.vertex_origin[vb];
    if (a > b) std::swap(a, b);
    all.insert({a, b});
    if (added[e]) extra.insert({a, b});
    if (cone_seam[e]) coned.insert({a, b});
    if (!wgraph.is_boundary(e)) length += wgraph.edge_length[e];
  }
  // Edges the repair cut open (orientation conflicts of a non-orientable component, split non-manifold edges) are
  // boundary edges of the surface twice over: the UVs are split along them too, so they are seams as well.
  {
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
  }
  result.seams.assign(all.begin(), all.end());
  result.added_seams.assign(extra.begin(), extra.end());
  result.repair_seams.assign(repaired.begin(), repaired.end());
  result.cone_seams.assign(coned.begin(), coned.end());
  result.seam_length = result.metrics.area > 0.0 ? length / std::sqrt(result.metrics.area) : 0.0;
  // Areas were measured in the mesh's normalised frame: reported in the input's units.
  result.metrics.area = mesh.frame.area(result.metrics.area);
  for (ChartReport& r : result.charts) r.metrics.area = mesh.frame.area(r.metrics.area);
  // Last guard: every stage above keeps UVs finite; a non-finite one is a defect and is never returned.
  for (Eigen::Index t = 0; t < input_m; ++t)
    if (!result.uv.row(t).allFinite())
      throw std::logic_error("internal error: unwrap computed a non-finite UV for input triangle " + std::to_string(t) +
                             " (chart " + std::to_string(result.chart[t]) + ")");
  clock.lap("output");
  report_progress(options.progress, 1.0, "done");
  return result;
}

}  // namespace genusmap
