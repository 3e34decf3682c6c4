#pragma once
/// @file remove_handles.h
/// Lee et al.'s genus reduction: every handle of a closed genus-n surface S removed, so that S becomes a genus-0
/// positive mesh O and each removed part a closed genus-0 negative mesh N_i, with S = (O ∪ union parts) − difference
/// parts.
///
/// Per component, in rounds: the handle loops of the surface so far (handle_loops, tunnel loops first, min-cut
/// smoothed, never through a cap of an earlier round); per loop whose strip (grow_handle_strip) is clear of every other
/// strip of the round, the strip is removed and each of its two boundaries closed by a Poisson cap (poisson_cap). A
/// loop that touches another's strip waits for the next round, which looks for loops again on the surface with the
/// round's handles removed, so that every handle is removed however the loops lie. The negative part of a handle is its
/// strip and its two caps: it encloses air when the loop was a tunnel loop (a difference part: filling the hole added
/// it to O) and material when it was a handle loop (a union part: cutting the tube took it from O); which one is told
/// by the part's signed volume. O and every part are checked: closed, manifold, genus 0, outward oriented, no
/// self-intersections (CGAL); where O's caps intersect, the round's caps are made flat membranes and checked again.
/// Nothing that fails its checks is returned: remove_handles throws instead.

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/common/progress.h"
#include "genusmap/cut/handle_loops.h"
#include "genusmap/mesh/mesh.h"
#include "genusmap/sphere/handle_strip.h"
#include "genusmap/sphere/mesh_booleans.h"

namespace genusmap {

/// How a negative part makes S again from O.
enum class PartKind { difference, addition };
template <>
struct EnumNames<PartKind> {
  static constexpr const char* option = "part kind";
  static constexpr std::array<EnumName<PartKind>, 2> names{
      {{PartKind::difference, "difference"}, {PartKind::addition, "union"}}};
};

struct HandleRemovalOptions {
  HandleLoopOptions loops = tunnel_first();
  StripOptions strip;
  bool poisson = true;         ///< Poisson-stitched caps; false: flat cones (a centroid fan), for comparison
  bool reconstruction = true;  ///< check (O ∪ unions) − differences against S (genus, Hausdorff)
  /// close each hole by a cone (a fan to the centroid of its rim) first, reported; the cones stay on O, and S is the
  /// closed surface. false: a component with holes is refused.
  bool fill_holes = false;
  int max_subdivisions = 3;  ///< midpoint subdivisions of a component whose strips cannot be grown (after idle spells)
  int subdivide_below = 50000;  ///< ... only while it has fewer faces than this (a coarse mesh; a fine one gains none)
  /// rounds on an unchanged surface reuse its shortest-cycle loop candidates (ShortCycleMemo); false draws them
  /// again each round, for comparison (the same loops, more time)
  bool reuse_short_cycles = true;
  Progress progress;

  static HandleLoopOptions tunnel_first() {
    HandleLoopOptions o;
    o.prefer_tunnels = true;
    return o;
  }
};

struct RemovedHandle {
  int component = 0;
  int round = 0;          ///< the round of loop finding it was removed in
  std::vector<int> loop;  ///< the cut loop, as input vertices (a loop through a cap of an earlier round: -1)
  LoopKind loop_kind = LoopKind::unknown;
  PartKind kind = PartKind::difference;
  int strip_faces = 0;
  double growth_distance = 0.0;  ///< input units
  int smoothed_faces = 0;
  std::array<int, 2> rim_vertices{};  ///< boundary vertices of the two caps
  int cap_vertices = 0;               ///< interior vertices of the two caps together
  double bulge = 0.0;                 ///< the caps' dome height over their radius (the larger of the two)
  double rim_dihedral = 0.0;          ///< mean angle (radians) between surface and cap normals across the rims
  double fan_rim_dihedral = 0.0;      ///< the same for flat cone caps on the same rims
  bool fan_caps = false;  ///< the caps are flat centroid fans: with options.poisson, no Poisson cap passed the checks
};

struct Reconstruction {
  bool computed = false;
  bool ok = false;  ///< the Booleans succeeded, the genus is S's and the distance within 0.5% of the diagonal
  std::string error;
  int genus = -1;                 ///< of (O ∪ unions) − differences
  double hausdorff = -1.0;        ///< symmetric sampled Hausdorff distance to S (input units)
  double hausdorff_ratio = -1.0;  ///< the same over S's bounding-box diagonal
};

struct HandleRemovalResult {
  TriangleSurface positive;                ///< O (input units): every component, its handles removed
  std::vector<TriangleSurface> negatives;  ///< N_i (input units), outward oriented
  std::vector<PartKind> kinds;             ///< per negative
  std::vector<RemovedHandle> handles;      ///< per negative
  VectorXi positive_origin;                ///< per vertex of O: the mesh vertex it is, or -1 (a cap vertex)
  std::vector<VectorXi> negative_origin;   ///< per negative, per vertex: the mesh vertex it is, or -1
  /// per mesh vertex: 0 if it lies on O, i + 1 if only on N_i (a vertex inside a strip); and its row there
  VectorXi vertex_piece, vertex_row;
  int genus = 0;  ///< of S (all components)
  /// Some part runs over the caps of an earlier round's parts (where no loop off the caps was left): S is then
  /// O with the parts undone in reverse order (each a union or a difference), not (O ∪ unions) − differences.
  bool overlapping = false;
  /// The negatives (indices) in the order their Booleans make S again from O: without overlapping parts the unions,
  /// then the differences (parts apart commute); with them, every part in reverse order of removal. The reconstruction
  /// check, the morph and Blender's modifiers all apply them in this order.
  std::vector<int> boolean_order;
  Reconstruction reconstruction;
  Findings findings;
};

/// @param[in] mesh  from build_mesh: every component orientable, and closed unless options.fill_holes
/// Degenerate faces (collinear corners) are flipped away, reported. Throws std::invalid_argument for a component with
/// holes (unless options.fill_holes) or one that is not orientable, a surface that intersects itself, or a degenerate
/// face no flip mends; std::runtime_error naming the handle and check that failed when some handle cannot be removed;
/// Cancelled on request.
HandleRemovalResult remove_handles(const Mesh& mesh, const HandleRemovalOptions& options = {});

}  // namespace genusmap
