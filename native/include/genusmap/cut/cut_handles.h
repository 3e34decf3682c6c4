#pragma once
/// @file cut_handles.h
/// Cut Handles: per connected component, find the g handles with the Reeb graph of a harmonic field, cut each with
/// one smooth non-separating loop, then join all boundaries into one so the surface opens into a disk; verify it; fall
/// back to the tree-cotree cut graph when the Reeb path does not verify.

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/cut/min_cut_smoothing.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/mesh/mesh.h"

namespace genusmap {

/// How the boundaries are linked into one (option "join").
enum class JoinMethod { geodesic, parameter };
template <>
struct EnumNames<JoinMethod> {
  static constexpr const char* option = "join";
  static constexpr std::array<EnumName<JoinMethod>, 2> names{
      {{JoinMethod::geodesic, "geodesic"}, {JoinMethod::parameter, "parameter"}}};
};

/// How a component was cut (ComponentCut::method).
enum class CutMethod { reeb, reeb_tree_cotree, tree_cotree, already_disk, single_cut, skipped };
template <>
struct EnumNames<CutMethod> {
  static constexpr const char* option = "cut method";
  static constexpr std::array<EnumName<CutMethod>, 6> names{{{CutMethod::reeb, "reeb"},
                                                             {CutMethod::reeb_tree_cotree, "reeb+tree-cotree"},
                                                             {CutMethod::tree_cotree, "tree-cotree"},
                                                             {CutMethod::already_disk, "already-disk"},
                                                             {CutMethod::single_cut, "single-cut"},
                                                             {CutMethod::skipped, "skipped"}}};
};

struct CutOptions {
  LoopStyle loop_style = LoopStyle::lee;   ///< Lee et al.'s Reeb-cycle paths, or Para-Graph's meridians
  JoinMethod join = JoinMethod::geodesic;  ///< how boundaries are linked into one
  bool handles_only = false;               ///< cut the g handle loops only; do not join boundaries into a disk
  bool smoothing = true;                   ///< min-cut smoothing of every loop (Lee eq. 1)
  SmoothingOptions smoothing_options;      ///< strip width and crease weight
  bool force_tree_cotree = false;          ///< skip the Reeb path (for comparisons)
  bool prefer_tunnels = false;             ///< HandleLoopOptions::prefer_tunnels
};

struct CutLoop {
  std::vector<int> vertices;  ///< vertices of the closed loop, in order
  LoopKind kind = LoopKind::unknown;
  double length = 0.0;  ///< in the input's units (not the mesh's normalised frame)
  int component = 0;
  bool smoothed = false;
};

struct ComponentCut {
  int index = 0;
  int genus = 0;
  int boundary_loops = 0;
  int reeb_loops = -1;       ///< loops of the Reeb graph (-1: not computed)
  int critical_points = -1;  ///< critical vertices of the field
  CutMethod method = CutMethod::skipped;
  int loops = 0;         ///< handle loops cut
  int cotree_loops = 0;  ///< of those, loops the Reeb cycles did not give, drawn from a tree-cotree decomposition
  bool disk = false;     ///< verified: the cut-open component is one disk (or, handles only: genus 0, connected)
  std::string reason;    ///< why the fallback was used or the component skipped; empty otherwise
};

/// A handle cut. cut_handles numbers its vertices by the Mesh (split vertices of the repaired surface);
/// to_input_numbering gives the same cut in the input's vertex numbering, as every result handed to a user is.
struct CutResult {
  std::vector<std::array<int, 2>> seams;  ///< vertex pairs, each a mesh edge
  std::vector<CutLoop> loops;
  std::vector<ComponentCut> components;
  double seam_length = 0.0;  ///< total seam length, in the input's units
  /// per Mesh vertex: the step at which its component's harmonic field factorization eliminated it (its seeds last;
  /// -1 in a component that solved no field), so that systems on a chart of the component (its interior vertices) can
  /// order their factorization by it (ranked_order) instead of computing an order of their own; empty if no component
  /// solved a field. Mesh numbering only: to_input_numbering leaves it out.
  std::vector<int> vertex_rank;
  Findings findings;  ///< warnings and timings per stage
};

/// @param[in] mesh  from build_mesh; non-orientable components are skipped with a reason
/// @param[in] face_polygon  optional, per Mesh face: the user's polygon it belongs to. An edge between two faces of
///            the same polygon (a triangulation diagonal) never becomes a seam, so seams land on the user's own edges.
/// @param[in] mesh_graph  optional: build_surface_graph(mesh.positions, mesh.surface.faces), when the caller has it
///            (a component that is the whole mesh then works on it instead of building its own)
/// Throws std::invalid_argument for an unsupported option.
/// @return the cut in the Mesh's vertex numbering (pass it to to_input_numbering for the input's)
CutResult cut_handles(const Mesh& mesh, const CutOptions& options = {}, const VectorXi* face_polygon = nullptr,
                      const SurfaceGraph* mesh_graph = nullptr);

/// The cut `cut` (Mesh vertex numbering, from cut_handles(mesh, ...)) in the input's vertex numbering: every seam
/// vertex and loop vertex v becomes mesh.surface.vertex_origin[v]; everything else is copied. Welded or split
/// vertices therefore name the input vertex they came from, the numbering of the V given to build_mesh.
/// Throws std::invalid_argument for a vertex outside the mesh.
CutResult to_input_numbering(const CutResult& cut, const Mesh& mesh);

}  // namespace genusmap
