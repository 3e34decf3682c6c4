#pragma once
/// @file spherical_embedding.h
/// Maps every component of a genus-0 mesh onto its own unit sphere, bijectively, and proves it.
///
/// Per component: holes capped (or the component refused, by option); a start that cannot fold in the plane
/// (stereographic_start: a harmonic disk map of the surface punctured at one vertex star, projected onto the sphere);
/// the Mobius normalisation that puts the surface's area centre at the origin (mobius_centering); a refinement that
/// never lets a triangle flip (sphere_refinement): conformal, or area-balanced (symmetric Dirichlet). Every map is
/// certified (certify_sphere_map: every chordal triangle positive and the spherical areas summing to 4 pi), after
/// every stage that moves it; a stage whose result fails is undone.

#include <array>
#include <vector>

#include "genusmap/common/enum_names.h"
#include "genusmap/common/findings.h"
#include "genusmap/common/progress.h"
#include "genusmap/mesh/mesh.h"
#include "genusmap/sphere/sphere_metrics.h"

namespace genusmap {

enum class SphereMode { conformal, area_balanced };
template <>
struct EnumNames<SphereMode> {
  static constexpr const char* option = "sphere_mode";
  static constexpr std::array<EnumName<SphereMode>, 2> names{
      {{SphereMode::conformal, "conformal"}, {SphereMode::area_balanced, "area_balanced"}}};
};

/// What to do with a component that has holes (boundary loops).
enum class SphereHoles { fill, refuse };
template <>
struct EnumNames<SphereHoles> {
  static constexpr const char* option = "holes";
  static constexpr std::array<EnumName<SphereHoles>, 2> names{
      {{SphereHoles::fill, "fill"}, {SphereHoles::refuse, "refuse"}}};
};

struct SphereOptions {
  SphereMode mode = SphereMode::conformal;
  SphereHoles holes = SphereHoles::fill;  ///< fill: close each hole with a cone (reported) for the map
  int iterations = -1;                    ///< refinement sweeps; < 0: the mode's default (conformal 10, area 300)
  double tolerance = 1e-4;                ///< a sweep lowering the energy by less than this fraction ends refinement
  Progress progress;
};

/// How a component's map was started (spherical_embedding.cpp, certified_start): a punctured disk mapped
/// conformally (BFF) or harmonically onto a circle, then wrapped onto the sphere; an annulus on a cylinder; the
/// progressive coarse-to-fine start.
enum class SphereStart { none, conformal_disk, circle_disk, cylinder, progressive };
template <>
struct EnumNames<SphereStart> {
  static constexpr const char* option = "start";
  static constexpr std::array<EnumName<SphereStart>, 5> names{{{SphereStart::none, "none"},
                                                               {SphereStart::conformal_disk, "conformal_disk"},
                                                               {SphereStart::circle_disk, "circle_disk"},
                                                               {SphereStart::cylinder, "cylinder"},
                                                               {SphereStart::progressive, "progressive"}}};
};

struct SphereComponent {
  int index = 0;  ///< the mesh's component
  int vertices = 0;
  int faces = 0;
  int capped_holes = 0;                   ///< holes closed for the map (their cone vertices are not in the result)
  SphereStart start = SphereStart::none;  ///< the start the refinement began from
  int puncture = -1;                      ///< the mesh vertex whose star was removed for the start
  int mobius_iterations = 0;
  int steps = 0;                ///< whole-surface (Sobolev) descent steps run
  int sweeps = 0;               ///< vertex-wise refinement sweeps run
  double initial_energy = 0.0;  ///< of the refinement, per unit area, before and after
  double energy = 0.0;
  SphereCertificate certificate;  ///< of the map of the (capped) component
  SphereDistortion distortion;    ///< of the component's own triangles
};

struct SphereResult {
  /// On the unit sphere of its component, one row per vertex of `faces`. When the repaired mesh has exactly the
  /// input's vertices (no vertex split, welded or unused), those are the input's vertices in the input's order.
  RowMatrixX3d positions;
  RowMatrixX3i faces;            ///< the triangles the positions belong to (the repaired mesh's, over the rows above)
  VectorXi vertex_origin;        ///< per row of positions: the input vertex
  VectorXi vertex_component;     ///< per row of positions: its component (the sphere it lies on)
  VectorXi face_origin;          ///< per row of faces: the input triangle
  bool input_numbering = false;  ///< the rows of positions are the input's vertices
  std::vector<SphereComponent> components;
  SphereDistortion distortion;  ///< over every component (area-weighted means of the components')
  bool bijective = false;       ///< every component's certificate holds
  Findings findings;
};

/// @param[in] mesh  from build_mesh; every component closed (or with holes and options.holes == fill), orientable,
///                  genus 0, with a non-zero area
/// Throws std::invalid_argument naming the first component that cannot be mapped and why (genus, holes,
/// non-orientable, no area); Cancelled if options.progress asks to stop.
SphereResult spherical_embedding(const Mesh& mesh, const SphereOptions& options = {});

}  // namespace genusmap
