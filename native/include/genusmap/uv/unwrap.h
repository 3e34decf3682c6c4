#pragma once
/// @file unwrap.h
/// Unwrap (any genus): cut the surface into disks (the user's seams, plus Cut Handles inside any chart that is not yet
/// a disk, or Cut Handles alone), verify every chart is a disk, map each chart with the chosen method, measure it,
/// and pack the charts into the unit square.

#include <array>
#include <string>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/common/progress.h"
#include "genusmap/cut/cut_handles.h"
#include "genusmap/mesh/mesh.h"
#include "genusmap/uv/boundary_map.h"
#include "genusmap/uv/distortion_cones.h"
#include "genusmap/uv/uv_metrics.h"

namespace genusmap {

/// The map of each chart (option "method"); the names are what the user types.
enum class UnwrapMethod { automatic, tutte, mean_value, harmonic, conformal, boundary_first };
template <>
struct EnumNames<UnwrapMethod> {
  static constexpr const char* option = "method";
  static constexpr std::array<EnumName<UnwrapMethod>, 6> names{{{UnwrapMethod::automatic, "auto"},
                                                                {UnwrapMethod::tutte, "tutte"},
                                                                {UnwrapMethod::mean_value, "mvc"},
                                                                {UnwrapMethod::harmonic, "harmonic"},
                                                                {UnwrapMethod::conformal, "conformal"},
                                                                {UnwrapMethod::boundary_first, "bff"}}};
};

struct UnwrapOptions {
  UnwrapMethod method =
      UnwrapMethod::automatic;  ///< automatic: flip-free symmetric Dirichlet refinement, free boundary
  BoundaryShape boundary = BoundaryShape::circle;  ///< fixed boundary of tutte / mean_value / harmonic
  BoundarySpacing spacing = BoundarySpacing::arc_length;
  int iterations = 100;         ///< most refinement iterations per chart (automatic)
  double tolerance = 1e-3;      ///< refinement stops when an iteration gains less than this fraction (of the energy
                                ///< above the isometric 4)
  double target_energy = 4.4;   ///< refinement stops (or is skipped) once a chart's mean energy is at most this:
                                ///< 4 is an isometry, 4.4 is within 10% of one; 0 refines to convergence
  bool prevent_overlap = true;  ///< refinement keeps each chart's boundary a simple polygon
  bool fill_holes = true;       ///< automatic seams: holes other than each component's longest stay holes inside the
                                ///< chart (closed by virtual cones for the cut and the map) instead of being linked
  bool start_from_conformal = true;  ///< also consider BFF (when verified bijective) as the refinement's start
  int balance_steps = 3;          ///< automatic: conjugate-gradient steps choosing BFF's boundary scale for less area
                                  ///< distortion (see BoundaryFirstFlattening::area_balanced_scale); 0: u_B = 0
  double conformal_weight = 0.0;  ///< refinement energy: symmetric Dirichlet + this times the conformal (MIPS) energy
  bool pack = true;               ///< pack into the unit square (false: each chart keeps UV area = its 3D area)
  double margin = 0.01;           ///< packing gap, fraction of the square
  CutOptions cut;                 ///< how charts that are not disks are cut
  ConeOptions cones;              ///< automatic seams: cones (cut to the boundary) where a chart would stretch most
  Progress progress;              ///< fraction done and stage; returning false cancels (Cancelled is thrown)
};

struct ChartReport {
  int index = 0;
  int faces = 0;
  std::string method;         ///< the map actually used, e.g. "symmetric-dirichlet", "harmonic", "conformal"
  int cones = 0;              ///< cones placed in it (automatic seams), each joined to the boundary by a seam
  int iterations = 0;         ///< refinement iterations
  double initial_energy = 0;  ///< symmetric Dirichlet energy of the starting map (refinement only)
  bool disk = false;          ///< verified: one component, chi = 1, one boundary loop
  UVMetrics metrics;
  std::string note;  ///< why a fallback was taken or the chart left unmapped; empty otherwise
};

struct UnwrapResult {
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> uv;  ///< per input triangle: (u0 v0 u1 v1 u2 v2)
  VectorXi chart;                         ///< per input triangle (-1: dropped by the repair, or not a disk)
  std::vector<std::array<int, 2>> seams;  ///< input vertex pairs of every seam edge used (incl. edges the repair cut)
  std::vector<std::array<int, 2>> added_seams;  ///< those the handle cut added
  std::vector<std::array<int, 2>>
      repair_seams;                            ///< those the repair cut (orientation clashes, split non-manifold edges)
  std::vector<std::array<int, 2>> cone_seams;  ///< those that join distortion cones to their chart's boundary
  std::vector<ChartReport> charts;
  UVMetrics metrics;                 ///< over all charts (overlaps summed over charts)
  double seam_length = 0.0;          ///< seam length / sqrt(surface area)
  double packing_efficiency = -1.0;  ///< -1 when not packed
  std::vector<ComponentCut> cut;     ///< the handle cut per component (empty if none was needed)
  Findings findings;
};

/// @param[in] mesh  from build_mesh; input_faces  the F it was built from (to return UVs per input corner)
/// @param[in] seams  optional user seams as input vertex pairs (mesh edges); null: cut automatically
/// @param[in] tri_polygon  optional, per input triangle: the user's polygon (seams never use polygon diagonals)
/// Throws std::invalid_argument for a seam that is not an edge or a bad option; Cancelled when progress says so.
UnwrapResult unwrap(const Mesh& mesh, const Eigen::Ref<const RowMatrixX3i>& input_faces, const UnwrapOptions& options,
                    const std::vector<std::array<int, 2>>* seams = nullptr, const VectorXi* tri_polygon = nullptr);

}  // namespace genusmap
