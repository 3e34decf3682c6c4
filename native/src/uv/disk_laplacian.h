#pragma once
// Internal to the uv module: the cotangent Laplacian of a disk split into its interior and boundary blocks, with the
// angle sums, as used by the conformal scale-factor problems (boundary first flattening, cone placement).

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "genusmap/common/types.h"
#include "genusmap/geometry/cotan_laplacian.h"
#include "genusmap/geometry/surface_graph.h"

namespace genusmap::uv_internal {

struct DiskLaplacian {
  std::vector<int> index;             // per vertex: interior unknown, or -1 on the boundary loop
  std::vector<int> interior_vertex;   // per interior unknown: the vertex
  std::vector<int> position_on_loop;  // per vertex: its index on the loop, or -1
  Eigen::VectorXd angle_sum;          // per vertex: sum of its corner angles
  std::vector<double> weight;         // per edge: (cot a + cot b) / 2, exact (the conformal structure)
  Eigen::SparseMatrix<double> Aii;    // interior x interior block: its lower triangle only
  Eigen::SparseMatrix<double> Aib;    // interior x loop block
  int interior() const { return static_cast<int>(interior_vertex.size()); }
  // Angle defect 2 pi - angle sum of every interior unknown (the discrete Gaussian curvature).
  Eigen::VectorXd interior_curvature() const {
    Eigen::VectorXd K(interior());
    for (int i = 0; i < interior(); ++i) K[i] = 2.0 * M_PI - angle_sum[interior_vertex[i]];
    return K;
  }
};

// clamp > 0: every weight is raised to at least clamp times the mean |weight| (positive definite even on meshes with
// many obtuse angles, at the cost of the exact conformal structure).
inline DiskLaplacian disk_laplacian(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                    const SurfaceGraph& graph, const std::vector<int>& loop, double clamp = 0.0) {
  DiskLaplacian d;
  CotanOptions exact;
  exact.exact = true;
  d.weight = cotan_edge_weights(V, F, graph, exact, &d.angle_sum);
  if (clamp > 0.0 && !d.weight.empty()) {
    double mean = 0.0;
    for (double w : d.weight) mean += std::abs(w);
    mean /= static_cast<double>(d.weight.size());
    for (double& w : d.weight) w = std::max(w, clamp * mean);
  }
  DirichletLaplacian split = dirichlet_laplacian(graph, d.weight, loop);
  d.index = std::move(split.index);
  d.interior_vertex = std::move(split.free_vertex);
  d.position_on_loop = std::move(split.fixed_position);
  d.Aii = std::move(split.Aff);
  d.Aib = std::move(split.Afx);
  return d;
}

}  // namespace genusmap::uv_internal
