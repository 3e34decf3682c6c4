#include "genusmap/topology/graph_components.h"

#include <algorithm>

namespace genusmap {

bool GraphComponents::all_disks() const {
  if (shared_vertex) return false;
  for (const GraphComponent& c : components)
    if (!c.disk()) return false;
  return true;
}

GraphComponents graph_components(const SurfaceGraph& g) {
  GraphComponents out;
  const int count = face_components(g, out.face_component);
  const std::vector<int>& component = out.face_component;
  out.components.assign(static_cast<size_t>(count), GraphComponent{});
  auto of_edge = [&](int e) { return component[std::max(g.edge_faces[e][0], g.edge_faces[e][1])]; };
  for (int f = 0; f < g.face_count; ++f) {
    ++out.components[component[f]].faces;
    ++out.components[component[f]].euler_characteristic;
  }
  for (int e = 0; e < g.edge_count(); ++e) --out.components[of_edge(e)].euler_characteristic;
  std::vector<int> seen;  // the components around one vertex
  for (int v = 0; v < g.vertex_count; ++v) {
    seen.clear();
    for (int j = g.vertex_edge_start[v]; j < g.vertex_edge_start[v + 1]; ++j) {
      const int here = of_edge(g.vertex_edges[j]);
      if (std::find(seen.begin(), seen.end(), here) == seen.end()) seen.push_back(here);
    }
    for (int c : seen) ++out.components[c].euler_characteristic;  // a shared vertex counts in each component
    out.shared_vertex = out.shared_vertex || seen.size() > 1;
  }
  for (const std::vector<int>& loop : boundary_loops(g)) {
    const int e = find_edge(g, loop[0], loop[1 % loop.size()]);
    if (e >= 0 && g.is_boundary(e)) ++out.components[of_edge(e)].boundary_loops;
  }
  return out;
}

}  // namespace genusmap
