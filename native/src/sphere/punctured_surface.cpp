#include "genusmap/sphere/punctured_surface.h"

#include "genusmap/geometry/triangle_kernels.h"

namespace genusmap {

PuncturedSurface puncture_surface(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                  const std::vector<int>& punctures) {
  PuncturedSurface d;
  std::vector<char> removed(static_cast<size_t>(V.rows()), 0);
  for (int p : punctures) removed[p] = 1;
  d.local.assign(static_cast<size_t>(V.rows()), -1);
  for (Eigen::Index v = 0; v < V.rows(); ++v)
    if (!removed[v]) {
      d.local[v] = static_cast<int>(d.surface.size());
      d.surface.push_back(static_cast<int>(v));
    }
  d.V.resize(static_cast<Eigen::Index>(d.surface.size()), 3);
  for (size_t i = 0; i < d.surface.size(); ++i) d.V.row(static_cast<Eigen::Index>(i)) = V.row(d.surface[i]);
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const double a = triangle_area(V.row(F(f, 0)).transpose(), V.row(F(f, 1)).transpose(), V.row(F(f, 2)).transpose());
    d.total_area += a;
    if (removed[F(f, 0)] || removed[F(f, 1)] || removed[F(f, 2)])
      d.removed_area += a;
    else
      kept.push_back(static_cast<int>(f));
  }
  d.F.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t i = 0; i < kept.size(); ++i)
    for (int k = 0; k < 3; ++k) d.F(static_cast<Eigen::Index>(i), k) = d.local[F(kept[i], k)];
  return d;
}

}  // namespace genusmap
