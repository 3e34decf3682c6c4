#pragma once
/// @file graph_components.h
/// Face components of a manifold surface with their Euler characteristic and boundary loops, read from its edge
/// graph alone: the cheap check of a cut (is every chart a disk?) without building a Mesh.

#include <vector>

#include "genusmap/geometry/graph_primitives.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap {

struct GraphComponent {
  int faces = 0;
  int euler_characteristic = 0;  ///< V - E + F of the component
  int boundary_loops = 0;
  bool disk() const { return euler_characteristic == 1 && boundary_loops == 1; }
};

struct GraphComponents {
  std::vector<GraphComponent> components;
  std::vector<int> face_component;  ///< per face
  bool shared_vertex = false;       ///< a vertex belongs to faces of two components (then the counts are not a
                                    ///< surface's: each component counts it)
  /// one component, a disk, no shared vertex
  bool one_disk() const { return !shared_vertex && components.size() == 1 && components[0].disk(); }
  /// every component a disk, no shared vertex
  bool all_disks() const;
};

/// @param[in] graph  a SurfaceGraph (build_surface_graph), e.g. of a surface cut open by cut_open
GraphComponents graph_components(const SurfaceGraph& graph);

}  // namespace genusmap
