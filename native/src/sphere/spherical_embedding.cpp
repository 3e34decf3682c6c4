#include "genusmap/sphere/spherical_embedding.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "genusmap/common/stopwatch.h"
#include "genusmap/cut/fill_holes.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/geometry/triangle_kernels.h"
#include "genusmap/mesh/component_submesh.h"
#include "genusmap/solve/sparse_solver.h"
#include "genusmap/sphere/cylinder_start.h"
#include "genusmap/sphere/mobius_centering.h"
#include "genusmap/sphere/progressive_start.h"
#include "genusmap/sphere/sobolev_refinement.h"
#include "genusmap/sphere/sphere_refinement.h"
#include "genusmap/sphere/stereographic_start.h"

namespace genusmap {

namespace {

constexpr int kConformalSweeps = 10;
constexpr int kAreaSweeps = 300;
constexpr int kSobolevSteps = 100;
constexpr double kSobolevTolerance = 1e-5;
// Of each component's share of the progress, the part its start takes (the refinement takes the rest).
constexpr double kStartShare = 0.3;
// A certified conformal map with a mean quasi-conformal distortion above this is reported (well-shaped meshes stay
// within a few, needle or sliver triangles reach tens to hundreds).
constexpr double kFarFromConformal = 10.0;

// The component's surface ready for a sphere map: its own arrays, holes capped.
struct SpherePiece {
  Submesh sub;
  RowMatrixX3d V;  // the component's vertices, then one cone vertex per capped hole
  RowMatrixX3i F;  // its faces, then the caps' faces
  int holes = 0;
};

// The pattern of the surface's Laplacian (every vertex and edge; the values only keep it definite): the one
// fill-reducing elimination rank of it (elimination_rank) serves the start's and the descent's factorizations,
// whose matrices are its blocks, instead of an ordering each (at 1.5M triangles an ordering costs more than the
// numeric factorization).
Eigen::SparseMatrix<double> laplacian_pattern(const SurfaceGraph& graph) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(graph.vertex_count + 2 * graph.edge_count()));
  for (int v = 0; v < graph.vertex_count; ++v)
    entries.emplace_back(v, v, 1.0 + graph.vertex_edge_start[v + 1] - graph.vertex_edge_start[v]);
  for (const auto& ab : graph.edge_vertices) {
    entries.emplace_back(ab[0], ab[1], -1.0);
    entries.emplace_back(ab[1], ab[0], -1.0);
  }
  Eigen::SparseMatrix<double> A(graph.vertex_count, graph.vertex_count);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

std::string component_name(int c) { return "component " + std::to_string(c); }

SpherePiece prepare_piece(const Mesh& mesh, int c, const SphereOptions& options) {
  SpherePiece piece;
  piece.sub = component_submesh(mesh, c);
  if (!mesh.surface.component_orientable[c])
    throw std::invalid_argument(component_name(c) + " is not orientable, so it has no map onto a sphere");
  const SurfaceGraph graph = build_surface_graph(piece.sub.positions, piece.sub.faces);
  const std::vector<std::vector<int>> loops = boundary_loops(graph);
  const int b = static_cast<int>(loops.size());
  const int genus = (2 - euler_characteristic(graph) - b) / 2;
  if (genus != 0)
    throw std::invalid_argument(component_name(c) + " has genus " + std::to_string(genus) +
                                "; one sphere maps only a genus-0 surface (a genus-n surface must first be split into "
                                "genus-0 pieces by removing its handles)");
  double area = 0.0;
  for (Eigen::Index f = 0; f < piece.sub.faces.rows(); ++f)
    area += triangle_area(piece.sub.positions.row(piece.sub.faces(f, 0)).transpose(),
                          piece.sub.positions.row(piece.sub.faces(f, 1)).transpose(),
                          piece.sub.positions.row(piece.sub.faces(f, 2)).transpose());
  if (!(area > 0.0))
    throw std::invalid_argument(component_name(c) + " has no area (its vertices are collinear or coincide)");
  if (b > 0 && options.holes == SphereHoles::refuse)
    throw std::invalid_argument(component_name(c) + " has " + std::to_string(b) +
                                " hole(s) (boundary loops), and holes='refuse'; holes='fill' caps them for the map");
  piece.holes = b;
  if (b == 0) {
    piece.V = piece.sub.positions;
    piece.F = piece.sub.faces;
    return piece;
  }
  FilledSurface filled = cap_holes(piece.sub.positions, piece.sub.faces, loops);
  piece.V = std::move(filled.positions);
  piece.F = std::move(filled.faces);
  return piece;
}

// Per vertex, a third of the area of its triangles: the surface's area as point masses for the Mobius centring.
Eigen::VectorXd vertex_areas(const RowMatrixX3d& V, const RowMatrixX3i& F) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(V.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double t = triangle_area(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose());
    for (int k = 0; k < 3; ++k) a[F(f, k)] += t / 3.0;
  }
  return a;
}

void normalise_rows(RowMatrixX3d& P) {
  for (Eigen::Index i = 0; i < P.rows(); ++i) P.row(i).normalize();
}

// The certificate, and every chordal triangle still positive once the positions are rounded to float32 (what a
// Blender shape key stores): a map that is a bijection only in double precision (a part crowded into a few ulps)
// is not accepted where another is at hand.
bool certified(const RowMatrixX3i& F, const RowMatrixX3d& P) {
  return certify_sphere_map(F, P).bijective() && float32_flips(F, P) == 0;
}

// A start made positive where it can be, then Mobius-centred; the centred map if it certifies, else the start as it
// is (certified or not: the caller compares).
RowMatrixX3d settle(const SpherePiece& piece, RowMatrixX3d P, const Eigen::VectorXd& weight, int& mobius_iterations) {
  normalise_rows(P);
  if (!certified(piece.F, P)) untangle_sphere_map(piece.F, P);
  RowMatrixX3d centred = P;
  const MobiusCentering m = mobius_center(centred, weight);
  normalise_rows(centred);
  if (!certified(piece.F, centred)) untangle_sphere_map(piece.F, centred);
  mobius_iterations = 0;
  // Centring keeps every point's orientation on the sphere but not necessarily every chordal triangle's.
  if (certified(piece.F, centred) || !certified(piece.F, P)) {
    mobius_iterations = m.iterations;
    return centred;
  }
  return P;
}

// The start of the map: in conformal mode the conformal (BFF) stereographic start, else the circle one, or, if neither
// certifies (a long shape's ends crowded below float32 or double precision), the cylinder start; in area-balanced
// mode the cylinder start (spread by area, what the mode asks for; the whole-surface descent then reaches the same
// energies as from the circle start, measured on spot, capsules, a graded sphere, an ellipsoid and blobby), else
// the circle one. If none certifies, the progressive (coarse-to-fine) start, which no number of limbs crowds (its
// triangles are only as round as their neighbours allow: a last resort for the refinement to start from), then
// stereographic starts punctured elsewhere.
RowMatrixX3d certified_start(const SpherePiece& piece, const SurfaceGraph& graph, const SphereOptions& options,
                             const std::vector<int>& rank, SphereComponent& report) {
  const Eigen::VectorXd weight = vertex_areas(piece.V, piece.F);
  struct Candidate {
    RowMatrixX3d P;
    bool bijective = false;
    double energy = 0.0;
    int puncture = -1, mobius = 0;
    SphereStart kind = SphereStart::none;
  };
  auto make = [&](SphereStart kind, int puncture, std::array<int, 2> poles) {
    Candidate c;
    c.kind = kind;
    try {
      if (kind == SphereStart::conformal_disk)
        c.P = conformal_stereographic_start(piece.V, piece.F, graph, puncture, rank);
      else if (kind == SphereStart::circle_disk)
        c.P = stereographic_start(piece.V, piece.F, graph, puncture);
      else if (kind == SphereStart::cylinder)
        c.P = cylinder_start(piece.V, piece.F, graph, poles, rank);
      else
        c.P = progressive_start(piece.V, piece.F);
    } catch (const std::invalid_argument&) {
      return c;  // this start does not apply to the surface (poles too close): the next one is tried
    } catch (const std::runtime_error&) {
      return c;  // this start could not be completed (a vertex found no place): the next one is tried
    }
    c.P = settle(piece, std::move(c.P), weight, c.mobius);
    c.bijective = certified(piece.F, c.P);
    c.puncture = kind == SphereStart::circle_disk || kind == SphereStart::conformal_disk ? puncture : poles[0];
    if (c.bijective && options.mode == SphereMode::area_balanced)
      c.energy = sphere_map_energy(piece.V, piece.F, c.P, SphereEnergy::symmetric_dirichlet);
    return c;
  };
  const std::array<int, 2> ends = farthest_pair(graph, piece.F(0, 0));
  std::vector<Candidate> tried;
  int puncture = -1;  // chosen when a disk start needs it (a pass over every vertex's angles)
  const auto chosen_puncture = [&]() {
    if (puncture < 0) puncture = choose_puncture(piece.V, piece.F, graph);
    return puncture;
  };
  if (options.mode == SphereMode::conformal) {
    tried.push_back(make(SphereStart::conformal_disk, chosen_puncture(), ends));
    if (!tried.back().bijective) tried.push_back(make(SphereStart::circle_disk, chosen_puncture(), ends));
    if (!tried.back().bijective) tried.push_back(make(SphereStart::cylinder, -1, ends));
  } else {
    tried.push_back(make(SphereStart::cylinder, -1, ends));
    if (!tried.back().bijective) tried.push_back(make(SphereStart::circle_disk, chosen_puncture(), ends));
  }
  bool any = false;
  for (const Candidate& c : tried) any = any || c.bijective;
  if (!any) {
    tried.push_back(make(SphereStart::progressive, -1, ends));
    any = tried.back().bijective;
  }
  if (!any) {
    Eigen::Index smallest = 0;
    weight.minCoeff(&smallest);
    for (int elsewhere : {static_cast<int>(smallest), ends[0], ends[1]}) {
      tried.push_back(make(SphereStart::circle_disk, elsewhere, ends));
      if (tried.back().bijective) break;
    }
  }
  const Candidate* best = nullptr;
  for (const Candidate& c : tried) {
    if (c.P.size() == 0) continue;
    if (!best || (c.bijective && (!best->bijective || c.energy < best->energy))) best = &c;
  }
  if (!best) throw std::logic_error("no sphere start could be built for a closed genus-0 surface");
  report.puncture =
      best->puncture >= 0 && best->puncture < piece.sub.mesh_vertex.size() ? piece.sub.mesh_vertex[best->puncture] : -1;
  report.mobius_iterations = best->mobius;
  report.start = best->kind;
  return best->P;
}

// The whole-surface descent (sobolev_refinement.h) on `P`, which removes what a start got wrong over the whole
// surface (a shear from a puncture's star longer one way than the other) before the vertex-wise sweeps polish what
// is local. In conformal mode kept only up to the map of lowest mean quasi-conformal distortion, the measure the
// mode is for (on a polyhedral surface the energy's minimum spreads the distortion around cone-like vertices onto
// their neighbours); after the cylinder start, which spreads a long shape by area, it shrinks the ends toward the
// conformal map's exponentially small ones. Every step keeps the map bijective as stored in float32, so a long or
// crowded shape is refined only as far as storage allows. Returns the steps kept.
int descend_whole_surface(const SpherePiece& piece, RowMatrixX3d& P, const SphereRefineOptions& refine, SphereMode mode,
                          const std::vector<int>& rank) {
  SphereRefineOptions global = refine;
  global.sweeps = kSobolevSteps;
  global.tolerance = kSobolevTolerance;
  if (mode == SphereMode::area_balanced) return sobolev_refine_sphere_map(piece.V, piece.F, P, global, {}, rank).sweeps;
  const MapMeasure quasi_conformal = [&](const RowMatrixX3d& Q) {
    return sphere_distortion(piece.V, piece.F, Q).quasi_conformal_mean;
  };
  return sobolev_refine_sphere_map(piece.V, piece.F, P, global, quasi_conformal, rank).sweeps;
}

// Refines P, reporting to `progress` over 0..1: the whole-surface descent the first half, the sweeps the second.
void refine(const SpherePiece& piece, RowMatrixX3d& P, const SphereOptions& options, const std::vector<int>& rank,
            const Progress& progress, SphereComponent& report) {
  SphereRefineOptions refine;
  refine.energy = options.mode == SphereMode::conformal ? SphereEnergy::conformal : SphereEnergy::symmetric_dirichlet;
  refine.sweeps = options.iterations >= 0 ? options.iterations
                                          : (options.mode == SphereMode::conformal ? kConformalSweeps : kAreaSweeps);
  refine.tolerance = options.tolerance;
  refine.progress = progress_range(progress, 0.0, 0.5);
  if (refine.sweeps == 0 || !certified(piece.F, P)) return;
  report.initial_energy = sphere_map_energy(piece.V, piece.F, P, refine.energy);
  RowMatrixX3d refined = P;
  report.steps = descend_whole_surface(piece, refined, refine, options.mode, rank);
  refine.progress = progress_range(progress, 0.5, 1.0);
  const SphereRefineResult r = refine_sphere_map(piece.V, piece.F, refined, refine);
  normalise_rows(refined);
  report.sweeps = r.sweeps;
  report.energy = r.energy;
  if (options.mode == SphereMode::conformal) {
    // The conformal energy is blind to Mobius transformations: centre again.
    RowMatrixX3d centred = refined;
    mobius_center(centred, vertex_areas(piece.V, piece.F));
    normalise_rows(centred);
    if (certified(piece.F, centred)) refined.swap(centred);
  }
  if (certified(piece.F, refined)) {
    P.swap(refined);
    return;
  }
  report.steps = report.sweeps = 0;  // the start is kept as it was
  report.energy = report.initial_energy;
}

void add_distortion(SphereDistortion& total, double& total_area, const SphereDistortion& d, double area) {
  const double before = total_area, after = total_area + area;
  auto mix = [&](double a, double b) { return after > 0.0 ? (a * before + b * area) / after : 0.0; };
  total.triangles += d.triangles;
  total.flipped += d.flipped;
  total.quasi_conformal_mean = mix(total.quasi_conformal_mean, d.quasi_conformal_mean);
  total.quasi_conformal_max = std::max(total.quasi_conformal_max, d.quasi_conformal_max);
  total.symmetric_dirichlet = mix(total.symmetric_dirichlet, d.symmetric_dirichlet);
  total.l2_stretch = std::sqrt(mix(total.l2_stretch * total.l2_stretch, d.l2_stretch * d.l2_stretch));
  total.area_distortion = mix(total.area_distortion, d.area_distortion);
  total_area = after;
}

// The result over the mesh's vertices, renumbered as the input's when the mesh has each input vertex exactly once.
void to_input_numbering(const Mesh& mesh, SphereResult& result) {
  const VectorXi& origin = mesh.surface.vertex_origin;
  result.faces = mesh.surface.faces;
  result.face_origin = mesh.surface.face_origin;
  result.vertex_origin = origin;
  std::vector<char> seen(static_cast<size_t>(mesh.input_vertex_count), 0);
  bool one_to_one = origin.size() == mesh.input_vertex_count;
  for (Eigen::Index v = 0; one_to_one && v < origin.size(); ++v) {
    one_to_one = origin[v] >= 0 && origin[v] < mesh.input_vertex_count && !seen[origin[v]];
    if (one_to_one) seen[origin[v]] = 1;
  }
  result.input_numbering = one_to_one;
  if (!one_to_one) return;
  RowMatrixX3d positions(result.positions.rows(), 3);
  VectorXi component(origin.size());
  for (Eigen::Index v = 0; v < origin.size(); ++v) {
    positions.row(origin[v]) = result.positions.row(v);
    component[origin[v]] = result.vertex_component[v];
  }
  result.positions.swap(positions);
  result.vertex_component.swap(component);
  for (Eigen::Index f = 0; f < result.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k) result.faces(f, k) = origin[result.faces(f, k)];
  result.vertex_origin = VectorXi::LinSpaced(origin.size(), 0, static_cast<int>(origin.size()) - 1);
}

}  // namespace

SphereResult spherical_embedding(const Mesh& mesh, const SphereOptions& options) {
  SphereResult result;
  Stopwatch clock(result.findings.timings);
  const int components = mesh.surface.component_count();
  std::vector<SpherePiece> pieces;
  pieces.reserve(static_cast<size_t>(components));
  for (int c = 0; c < components; ++c) pieces.push_back(prepare_piece(mesh, c, options));
  clock.lap("check");
  result.positions = RowMatrixX3d::Zero(mesh.vertex_count(), 3);
  result.vertex_component = VectorXi::Constant(mesh.vertex_count(), -1);
  result.bijective = components > 0;
  double total_area = 0.0;
  int capped = 0, first_capped = -1;
  for (int c = 0; c < components; ++c) {
    report_progress(options.progress, static_cast<double>(c) / components, "sphere");
    const SpherePiece& piece = pieces[c];
    SphereComponent report;
    report.index = c;
    report.vertices = static_cast<int>(piece.sub.positions.rows());
    report.faces = static_cast<int>(piece.sub.faces.rows());
    report.capped_holes = piece.holes;
    if (piece.holes > 0 && first_capped < 0) first_capped = c;
    capped += piece.holes;
    const SurfaceGraph graph = build_surface_graph(piece.V, piece.F);
    const std::vector<int> rank = elimination_rank(laplacian_pattern(graph));
    RowMatrixX3d P = certified_start(piece, graph, options, rank, report);
    clock.lap("start");
    refine(piece, P, options, rank,
           progress_range(options.progress, (c + kStartShare) / components, (c + 1.0) / components), report);
    clock.lap("refine");
    report.certificate = certify_sphere_map(piece.F, P);
    const RowMatrixX3d own = P.topRows(piece.sub.positions.rows());
    report.distortion = sphere_distortion(piece.sub.positions, piece.sub.faces, own);
    for (Eigen::Index v = 0; v < own.rows(); ++v) {
      result.positions.row(piece.sub.mesh_vertex[v]) = own.row(v);
      result.vertex_component[piece.sub.mesh_vertex[v]] = c;
    }
    double area = 0.0;
    for (Eigen::Index f = 0; f < piece.sub.faces.rows(); ++f)
      area += triangle_area(piece.sub.positions.row(piece.sub.faces(f, 0)).transpose(),
                            piece.sub.positions.row(piece.sub.faces(f, 1)).transpose(),
                            piece.sub.positions.row(piece.sub.faces(f, 2)).transpose());
    add_distortion(result.distortion, total_area, report.distortion, area);
    if (!report.certificate.bijective()) {
      result.bijective = false;
      result.findings.warnings.push_back({"sphere_not_bijective", report.certificate.flipped, c,
                                          "the sphere map of " + component_name(c) + " is not a certified bijection (" +
                                              std::to_string(report.certificate.flipped) + " of " +
                                              std::to_string(report.certificate.triangles) +
                                              " triangles not positive, spherical areas summing to " +
                                              std::to_string(report.certificate.area_sum / M_PI) + " pi)"});
    }
    if (options.mode == SphereMode::conformal && report.certificate.bijective() &&
        report.distortion.quasi_conformal_mean > kFarFromConformal)
      result.findings.warnings.push_back(
          {"sphere_far_from_conformal", 1, c,
           "the sphere map of " + component_name(c) + " is a bijection but far from conformal: quasi-conformal mean " +
               short_number(report.distortion.quasi_conformal_mean) + ", max " +
               short_number(report.distortion.quasi_conformal_max) +
               " (1 is conformal). Needle or sliver triangles, which the map cannot keep as thin, or a long thin "
               "shape, whose conformal map crowds below float32 precision, do this; a remesh into rounder "
               "triangles lowers it"});
    clock.lap("certify");
    result.components.push_back(std::move(report));
  }
  if (capped > 0)
    result.findings.repairs.push_back(
        {"holes_capped", capped, first_capped,
         std::to_string(capped) + " hole(s) closed by a cone for the sphere map (first in " +
             component_name(first_capped) + "); the result keeps only the mesh's own vertices"});
  to_input_numbering(mesh, result);
  report_progress(options.progress, 1.0, "done");
  return result;
}

}  // namespace genusmap
