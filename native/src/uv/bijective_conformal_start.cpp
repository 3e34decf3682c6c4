#include "bijective_conformal_start.h"

#include <memory>
#include <stdexcept>

#include "genusmap/uv/boundary_first_flattening.h"
#include "genusmap/uv/uv_overlaps.h"

namespace genusmap::uv_internal {

RowMatrixX2d bijective_conformal_start(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const std::vector<int>& loop, int balance_steps,
                                       std::string* name, const std::vector<int>& vertex_rank, const LentFactor* lent) {
  constexpr double kClamp = 1e-2;  // of the mean weight: enough to undo the flips seen on low-poly meshes (suzanne)
  for (double clamp : {0.0, kClamp}) {
    std::unique_ptr<BoundaryFirstFlattening> bff;
    try {
      bff = std::make_unique<BoundaryFirstFlattening>(V, F, graph, loop, clamp, vertex_rank,
                                                      clamp == 0.0 ? lent : nullptr);
    } catch (const std::runtime_error&) {
      continue;
    }
    // The area-balanced boundary scale lowers the distortion; where it folds the map (a steep scale change along
    // the boundary), half of it, then BFF's own u_B = 0, are tried: each costs two solves, no factorization.
    const Eigen::VectorXd g = bff->area_balanced_scale(balance_steps);
    const bool balanced = !g.isZero(0.0);
    for (double share : {1.0, 0.5, 0.0}) {
      if (share > 0.0 && !balanced) continue;
      RowMatrixX2d uv;
      try {
        uv = bff->flatten(share * g);
      } catch (const std::runtime_error&) {
        continue;
      }
      if (is_bijective_disk_map(F, uv, loop)) {
        if (name) {
          *name = clamp > 0.0 ? "bff with clamped weights" : "bff";
          if (share == 1.0)
            *name += ", area-balanced boundary";
          else if (share > 0.0)
            *name += ", half-balanced boundary";
        }
        return uv;
      }
    }
  }
  return {};
}

}  // namespace genusmap::uv_internal
