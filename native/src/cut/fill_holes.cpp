#include "genusmap/cut/fill_holes.h"

#include <stdexcept>
#include <string>

#include "genusmap/geometry/graph_primitives.h"

namespace genusmap {

FilledSurface cap_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                        const std::vector<std::vector<int>>& loops) {
  const Eigen::Index n = V.rows();
  Eigen::Index cone_faces = 0;
  for (size_t h = 0; h < loops.size(); ++h) {
    if (loops[h].size() < 3)
      throw std::invalid_argument("cap_holes: loop " + std::to_string(h) + " has " + std::to_string(loops[h].size()) +
                                  " vertices (a hole needs at least 3)");
    for (int v : loops[h])
      if (v < 0 || v >= n)
        throw std::invalid_argument("cap_holes: loop " + std::to_string(h) + " has vertex " + std::to_string(v) +
                                    ", not one of the surface's " + std::to_string(n));
    cone_faces += static_cast<Eigen::Index>(loops[h].size());
  }
  FilledSurface out;
  out.original_vertices = static_cast<int>(n);
  out.cones = static_cast<int>(loops.size());
  out.positions.resize(n + out.cones, 3);
  out.positions.topRows(n) = V;
  out.faces.resize(F.rows() + cone_faces, 3);
  out.faces.topRows(F.rows()) = F;
  Eigen::Index row = F.rows();
  for (size_t h = 0; h < loops.size(); ++h) {
    const std::vector<int>& loop = loops[h];
    const int apex = static_cast<int>(n + static_cast<Eigen::Index>(h));
    Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
    for (int v : loop) centre += V.row(v);
    out.positions.row(apex) = centre / static_cast<double>(loop.size());
    for (size_t i = 0; i < loop.size(); ++i)  // the loop runs with its faces: the cone runs against it
      out.faces.row(row++) << loop[(i + 1) % loop.size()], loop[i], apex;
  }
  return out;
}

FilledSurface fill_holes(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                         const SurfaceGraph& graph) {
  return cap_holes(V, F, boundary_loops(graph));
}

}  // namespace genusmap
