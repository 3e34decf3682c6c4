#pragma once
/// @file handle_loops.h
/// The handle loops of one connected orientable surface: g independent non-separating closed loops on mesh edges,
/// one per handle, each classed as a handle loop (it spans a disk inside the solid) or a tunnel loop (a disk outside).
/// They are found on the surface with its holes closed by cones (so holes add no loops), from the Reeb graph of a
/// harmonic field, one loop per cycle of the graph's cycle basis:
/// - Lee et al.: a representative vertex per step of the cycle (the one nearest the handle's centroid), joined to
///   the next one by a shortest path inside the node between them (Dijkstra). Deviation: the representatives are
///   taken on the cycle's arcs (contours) rather than inside its nodes, because with an exact Reeb graph two arcs
///   of a cycle can join the same pair of nodes (a torus: split below, merge above); paths between node
///   representatives would then run the same way twice, while paths between arc representatives go up one side of
///   the handle and down the other;
/// - Para-Graph: the meridian, an iso-contour of the field on the arc that closes the cycle, snapped to the edges just
///   below it.
/// Every loop passes the checks: it is a simple cycle of mesh edges, uses no blocked or boundary edge, no boundary
/// vertex and no edge of an earlier loop, and cuts exactly one more handle: the surface cut along it and the earlier
/// loops stays connected (and, where it shares a vertex with an earlier loop, the cut surface's genus is one less
/// than before; a loop that crosses another at a vertex can keep the surface connected and cut no handle). Each is
/// then optionally smoothed by a minimum cut (min_cut_smoothing), and kept smoothed only if the smoothed loop passes
/// the same checks. Handles whose Reeb cycle gives no such loop get one from a tree-cotree decomposition of the
/// surface cut open along the loops found so far (one at a time: each new loop changes that surface). Where no such
/// loop passes the checks (on a coarse mesh the loops so far can cover nearly every vertex), one earlier loop is taken
/// out and the rest redrawn from the cotree; if the Reeb loops cannot be completed at all, cotree loops alone are
/// used when they cut more handles; and where neither completes (a coarse lattice of bars whose every vertex is a
/// corner of a joint), the shortest loops through each vertex (Erickson and Whittlesey's systems of loops), shortest
/// first, completed the same way.
/// Nothing is cut: the loops are returned in the surface's own vertex numbering.

#include <array>
#include <memory>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/common/types.h"
#include "genusmap/cut/loop_kind.h"
#include "genusmap/cut/min_cut_smoothing.h"
#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/shortest_paths.h"
#include "genusmap/reeb/reeb_graph.h"

namespace genusmap {

/// How each handle's loop is drawn (option "mode").
enum class LoopStyle { lee, paragraph };
template <>
struct EnumNames<LoopStyle> {
  static constexpr const char* option = "mode";
  static constexpr std::array<EnumName<LoopStyle>, 2> names{
      {{LoopStyle::lee, "lee"}, {LoopStyle::paragraph, "paragraph"}}};
};

/// What drew a handle loop (HandleLoop::source): Lee's walk or the meridian of a Reeb cycle, or, for a handle whose
/// Reeb cycle gave no loop that passes the checks, a cycle of a tree-cotree decomposition (of the surface the other
/// loops leave, or, for the shortest loops, of the whole surface from one root).
enum class LoopSource { lee_walk, meridian, cotree };
template <>
struct EnumNames<LoopSource> {
  static constexpr const char* option = "loop source";
  static constexpr std::array<EnumName<LoopSource>, 3> names{
      {{LoopSource::lee_walk, "lee-walk"}, {LoopSource::meridian, "meridian"}, {LoopSource::cotree, "cotree"}}};
};

struct HandleLoopOptions {
  LoopStyle style = LoopStyle::lee;    ///< the loop tried first for each Reeb cycle: Lee's walk or the meridian
  bool smoothing = true;               ///< min-cut smoothing of every loop (Lee eq. 1)
  SmoothingOptions smoothing_options;  ///< strip width and crease weight
  /// per Reeb cycle, the candidates that are tunnel loops (classify_loop: they span a disk outside the solid, so a
  /// cap over them closes the hole) before the handle-type ones; each candidate is then classified (one winding
  /// number, time in proportion to the faces)
  bool prefer_tunnels = false;
  bool prefer_handles = false;  ///< the same with handle loops first (ignored if prefer_tunnels)
};

struct HandleLoop {
  std::vector<int> vertices;  ///< the closed loop: vertices of the surface, consecutive ones (and last, first) joined
  LoopKind kind = LoopKind::unknown;
  LoopSource source = LoopSource::lee_walk;
  int reeb_cycle = -1;    ///< the cycle of the Reeb graph's cycle basis it was drawn for (-1: a cotree loop)
  bool smoothed = false;  ///< replaced by its min-cut smoothing
};

struct HandleLoops {
  int genus = 0;                  ///< (2 - chi - boundary loops) / 2
  int boundary_loops = 0;         ///< holes of the surface (closed by cones for the search)
  int reeb_loops = -1;            ///< independent loops of the Reeb graph (-1: not computed, genus 0)
  int critical_points = -1;       ///< critical vertices of the field
  std::vector<HandleLoop> loops;  ///< independent and non-separating, at most `genus` of them
  /// per vertex of V: the step at which the field's factorization eliminated it (the seeds last), for later systems on
  /// the same vertices to order theirs by (see harmonic_field); empty when no field was solved (genus 0)
  std::vector<int> field_rank;
  std::vector<StageTime> timings;  ///< seeds, field, reeb, loops, smoothing
};

/// @param[in] V  #V by 3 positions of one connected, orientable, manifold surface (closed, or with any number of
///               boundary loops)
/// @param[in] F  #F by 3 faces, consistently oriented
/// @param[in] graph  build_surface_graph(V, F)
/// @param[in] blocked  per edge of `graph`: 1 if no loop may use it (e.g. polygon diagonals); empty: none
/// The shortest-cycle candidates of the last surface a call drew them on, for a caller that draws loops on one surface
/// several times with different options (handle removal's rounds that take nothing off): those candidates depend on
/// the surface, its blocked edges and its genus only, and they are the costliest of the routes on a coarse mesh
/// (a shortest-path tree from every vertex). Reused only where all of those are the same.
class ShortCycleMemo {
 public:
  ShortCycleMemo();
  ~ShortCycleMemo();
  void clear();
  bool empty() const { return !data; }  ///< no candidates kept yet
  struct Data;
  std::unique_ptr<Data> data;
};

/// @return the loops found; fewer than the genus when some handle got no loop that passes the checks
/// @param[in,out] memo  optional: see ShortCycleMemo
HandleLoops handle_loops(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph, const HandleLoopOptions& options = {},
                         const std::vector<char>& blocked = {}, ShortCycleMemo* memo = nullptr);

/// The same, building the edge graph itself.
HandleLoops handle_loops(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const HandleLoopOptions& options = {});

/// Edge ids of a closed vertex cycle (v0 v1 ... vk-1, back to v0); throws std::logic_error if two consecutive
/// vertices are not joined by an edge.
std::vector<int> cycle_edges(const SurfaceGraph& graph, const std::vector<int>& cycle);

/// True if cutting along `seam` (per edge) plus the edges of `cycle` leaves the faces connected.
bool keeps_connected(const SurfaceGraph& graph, const std::vector<char>& seam, const std::vector<int>& cycle);

/// Length of a closed vertex cycle.
double cycle_length(const Eigen::Ref<const RowMatrixX3d>& V, const std::vector<int>& cycle);

}  // namespace genusmap
