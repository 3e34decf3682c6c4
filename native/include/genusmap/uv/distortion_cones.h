#pragma once
/// @file distortion_cones.h
/// Seams that bound the area distortion of a conformal map of a disk. A conformal map scales lengths by e^u, where
/// the log scale factor u solves the Poisson problem A u = -K inside (cotangent Laplacian A, angle defects K) with
/// u = 0 on the boundary; a curved disk (a head with the neck as its boundary) has a large |u| far from the boundary,
/// which every conformal map, and every map near one, pays for in area distortion. Cones are placed greedily where
/// |u| is largest (Ben-Chen, Gotsman & Bunin 2008, "Conformal flattening by curvature prescription and metric
/// scaling"): a cone vertex gets u = 0 too, its curvature is left free, and u is updated from one Green's function
/// solve per cone on the one factorization. Each cone is then joined to the boundary by a shortest path that ends at
/// the boundary or at an earlier path (a Steiner tree grown one shortest path at a time), so cutting the paths leaves
/// a disk whose boundary passes through every cone.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"
#include "genusmap/solve/sparse_solver.h"

namespace genusmap {

struct ConeOptions {
  int max_cones = 12;      ///< most cones per disk (0: none)
  double max_scale = 4.0;  ///< stop once the predicted length scale factor stays within [1/max_scale, max_scale]
  int max_rejected = 12;   ///< unwrap: candidates whose cut disk does not map bijectively, each replaced by the next
                           ///< candidate, before the search stops (each costs a few conformal maps of the disk)
};

struct DistortionCones {
  std::vector<int> cones;                 ///< disk vertices, in the order they were placed
  std::vector<std::array<int, 2>> seams;  ///< disk vertex pairs (edges) of the paths that join them to the boundary
  double scale_before = 1.0;              ///< largest predicted length scale factor e^|u| without cones
  double scale_after = 1.0;               ///< with the cones (the cut paths lower it further)
  std::string note;                       ///< why fewer cones than needed were placed; empty otherwise
};

struct ConePlacement {
  std::vector<int> cones;     ///< disk vertices, in the order they were placed (a smaller budget gives a prefix)
  double scale_before = 1.0;  ///< largest predicted length scale factor e^|u| without cones
  double scale_after = 1.0;   ///< with all of them
  std::string note;           ///< the budget was reached before the limit; empty otherwise
  /// per disk vertex: its step in the elimination order of the factorization the cones were predicted with (-1 on
  /// the boundary). A fill-reducing order for the disk cut along the cone seams too (BoundaryFirstFlattening).
  std::vector<int> elimination_rank;
};

struct ConeJoin {
  std::vector<int> cones;                 ///< the cones that could be joined, in the given order
  std::vector<std::array<int, 2>> seams;  ///< disk vertex pairs (edges) of the paths
  std::string note;                       ///< a cone that could not be joined; empty otherwise
};

/// Greedy cone placement that can be resumed: the factorization of the disk's interior Laplacian and each cone's
/// Green's function are kept, so the placement continues from any set of cones and skips excluded vertices without
/// refactoring (unwrap replaces a cone whose cut disk does not map bijectively by the next candidate this way).
class ConePlacer {
 public:
  /// @param[in] V, F, graph, loop, blocked  as place_cones. Throws std::runtime_error if the scale factor solve fails.
  /// @param[in] vertex_rank  per disk vertex, an elimination step that orders the factorization (e.g. that of a field
  ///            solved on the surface the disk was cut from: no fill-reducing order is computed then); empty, or not
  ///            ranking every interior vertex distinctly: the factorization orders itself
  ConePlacer(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
             const SurfaceGraph& graph, const std::vector<int>& loop, const std::vector<char>& blocked = {},
             const std::vector<int>& vertex_rank = {});
  ~ConePlacer();
  ConePlacer(const ConePlacer&) = delete;
  ConePlacer& operator=(const ConePlacer&) = delete;

  /// Continues the greedy placement after `cones` (interior disk vertices, e.g. an earlier result): adds at most
  /// `budget` cones, each at the candidate vertex (not in `excluded`, per disk vertex or empty) of largest predicted
  /// |u| given the cones so far, while that |u| exceeds log(max_scale). Returns the added cones, in order.
  /// Throws std::invalid_argument for a cone that is not an interior vertex.
  std::vector<int> extend(const std::vector<int>& cones, int budget, double max_scale,
                          const std::vector<char>& excluded = {});
  /// Largest predicted length scale factor e^|u| over the interior given `cones` (empty: the disk's own).
  double scale(const std::vector<int>& cones);
  /// Largest predicted scale factor over the vertices a cone may still be placed at (not `excluded`, not blocked).
  double candidate_scale(const std::vector<int>& cones, const std::vector<char>& excluded = {});
  /// per disk vertex: its step in the factorization's elimination order (-1 on the boundary); see ConePlacement.
  const std::vector<int>& elimination_rank() const;
  /// Lends the factorization to a cut of the disk: refactors, in place and with the same elimination order, the
  /// interior block with the rows of every interior vertex not `kept` (per disk vertex) replaced by the identity's.
  /// The disk cut along seams through the dropped vertices has exactly the kept block as its interior block (the
  /// cut changes no cotangent weight), so its map needs no factorization of its own. LentFactor::row is per disk
  /// vertex. Empty (no solver) where the prediction does not use the exact cotangent weights. The next call of
  /// extend(), scale() or candidate_scale() that needs a new cone's Green's function restores the full block first.
  LentFactor lend_factor(const std::vector<char>& kept);

 private:
  struct Data;
  std::unique_ptr<Data> d_;
};

/// The greedy placement alone: one factorization and one solve per cone.
ConePlacement place_cones(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                          const SurfaceGraph& graph, const std::vector<int>& loop, const ConeOptions& options,
                          const std::vector<char>& blocked = {});

/// Joins `cones` to the boundary, nearest first, each by a shortest path (edge lengths) that ends at the boundary or
/// at an earlier path and uses no blocked edge: one Dijkstra per cone.
ConeJoin join_cones(const SurfaceGraph& graph, const std::vector<int>& loop, const std::vector<int>& cones,
                    const std::vector<char>& blocked = {});

/// place_cones then join_cones.
/// @param[in] V, F  a disk; graph  its SurfaceGraph; loop  its boundary loop
/// @param[in] blocked  per edge of graph (or empty): edges no seam may use (polygon diagonals, virtual faces); a
///                     vertex with only blocked edges is never a cone
DistortionCones distortion_cones(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                 const SurfaceGraph& graph, const std::vector<int>& loop, const ConeOptions& options,
                                 const std::vector<char>& blocked = {});

}  // namespace genusmap
