#pragma once
/// @file cut_handles.h
/// Cut Handles: per connected component, find the g handles with the Reeb graph of a harmonic field, cut each with
/// one smooth non-separating loop, then join all boundaries into one so the surface opens into a disk; verify it; fall
/// back to the tree-cotree cut graph when the Reeb path does not verify.

#include <string>
#include <vector>

#include "genusmap/common/findings.h"
#include "genusmap/cut/min_cut_smoothing.h"
#include "genusmap/mesh/mesh.h"

namespace genusmap {

enum class LoopStyle { lee, paragraph };
enum class JoinMethod { geodesic, parameter };
enum class CutMethod { reeb, reeb_tree_cotree, tree_cotree, already_disk, single_cut, skipped };
enum class LoopKind { handle, tunnel, unknown };

std::string to_string(LoopStyle s);
std::string to_string(JoinMethod j);
std::string to_string(CutMethod m);
std::string to_string(LoopKind k);

struct CutOptions {
  LoopStyle loop_style = LoopStyle::lee;   ///< Lee et al.'s Reeb-cycle paths, or Para-Graph's meridians
  JoinMethod join = JoinMethod::geodesic;  ///< how boundaries are linked into one
  bool handles_only = false;               ///< cut the g handle loops only; do not join boundaries into a disk
  bool smoothing = true;                   ///< min-cut smoothing of every loop (Lee eq. 1)
  SmoothingOptions smoothing_options;      ///< strip width and crease weight
  bool force_tree_cotree = false;          ///< skip the Reeb path (for comparisons)
};

struct CutLoop {
  std::vector<int> vertices;  ///< Mesh vertices of the closed loop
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
  int loops = 0;       ///< handle loops cut
  bool disk = false;   ///< verified: the cut-open component is one disk (or, handles only: genus 0, connected)
  std::string reason;  ///< why the fallback was used or the component skipped; empty otherwise
};

struct CutResult {
  std::vector<std::array<int, 2>> seams;  ///< Mesh vertex pairs, each a mesh edge
  std::vector<CutLoop> loops;
  std::vector<ComponentCut> components;
  double seam_length = 0.0;  ///< total seam length, in the input's units
  Findings findings;         ///< warnings and timings per stage
};

/// @param[in] mesh  from build_mesh; non-orientable components are skipped with a reason
/// @param[in] face_polygon  optional, per Mesh face: the user's polygon it belongs to. An edge between two faces of
///            the same polygon (a triangulation diagonal) never becomes a seam, so seams land on the user's own edges.
/// Throws std::invalid_argument for an unsupported option.
CutResult cut_handles(const Mesh& mesh, const CutOptions& options = {}, const VectorXi* face_polygon = nullptr);

}  // namespace genusmap
