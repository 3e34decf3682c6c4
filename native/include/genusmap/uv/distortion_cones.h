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
#include <string>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct ConeOptions {
  int max_cones = 12;      ///< most cones per disk (0: none)
  double max_scale = 4.0;  ///< stop once the predicted length scale factor stays within [1/max_scale, max_scale]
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
