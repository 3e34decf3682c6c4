#pragma once
// Internal to the uv module: the cotangent Laplacian of a disk split into its interior and boundary blocks, with the
// angle sums, as used by the conformal scale-factor problems (boundary first flattening, cone placement).

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "genusmap/common/types.h"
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

// Per edge of graph: (cot a + cot b) / 2 over its faces' opposite corners, exact (negative where obtuse angles make
// it so). If angle_sum is given it receives every vertex's sum of corner angles.
inline std::vector<double> cotan_edge_weights(const Eigen::Ref<const RowMatrixX3d>& V,
                                              const Eigen::Ref<const RowMatrixX3i>& F, const SurfaceGraph& graph,
                                              Eigen::VectorXd* angle_sum = nullptr) {
  std::vector<double> weight(static_cast<size_t>(graph.edge_count()), 0.0);
  if (angle_sum) *angle_sum = Eigen::VectorXd::Zero(graph.vertex_count);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    // |a x b| is twice the area at every corner
    const double twice_area = std::max((p[1] - p[0]).cross(p[2] - p[0]).norm(), 1e-300);
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d a = p[(c + 1) % 3] - p[c], b = p[(c + 2) % 3] - p[c];
      const double dot = a.dot(b);
      weight[graph.face_edges[f][(c + 1) % 3]] += 0.5 * dot / twice_area;
      if (angle_sum) (*angle_sum)[F(f, c)] += std::atan2(twice_area, dot);
    }
  }
  return weight;
}

// Appends one column of a compressed sparse matrix: its (row, value) entries sorted by row, entries of the same row
// (parallel edges, if a mesh has any) added up. written: the entries so far, advanced.
inline void append_column(std::vector<std::pair<int, double>>& column, int* inner, double* value, int& written) {
  std::sort(column.begin(), column.end());
  const int begin = written;
  for (const auto& [r, x] : column) {
    if (written > begin && inner[written - 1] == r) {
      value[written - 1] += x;
      continue;
    }
    inner[written] = r;
    value[written++] = x;
  }
}

// clamp > 0: every weight is raised to at least clamp times the mean |weight| (positive definite even on meshes with
// many obtuse angles, at the cost of the exact conformal structure).
inline DiskLaplacian disk_laplacian(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                    const SurfaceGraph& graph, const std::vector<int>& loop, double clamp = 0.0) {
  const int n = graph.vertex_count;
  const int k = static_cast<int>(loop.size());
  DiskLaplacian d;
  d.weight = cotan_edge_weights(V, F, graph, &d.angle_sum);
  if (clamp > 0.0 && !d.weight.empty()) {
    double mean = 0.0;
    for (double w : d.weight) mean += std::abs(w);
    mean /= static_cast<double>(d.weight.size());
    for (double& w : d.weight) w = std::max(w, clamp * mean);
  }
  d.index.assign(static_cast<size_t>(n), 0);
  for (int v : loop) d.index[v] = -1;
  for (int v = 0; v < n; ++v)
    if (d.index[v] >= 0) {
      d.index[v] = static_cast<int>(d.interior_vertex.size());
      d.interior_vertex.push_back(v);
    }
  d.position_on_loop.assign(static_cast<size_t>(n), -1);
  for (int i = 0; i < k; ++i) d.position_on_loop[loop[i]] = i;
  // A_II's lower triangle only (the sparse solvers read no more), straight into its compressed storage: column i
  // is interior vertex i, its diagonal, then its interior neighbours of higher index, increasing. A_IB's few
  // entries go through triplets.
  const int ni = d.interior();
  d.Aii.resize(ni, ni);
  d.Aib.resize(ni, k);
  std::vector<Eigen::Triplet<double>> aib;
  Eigen::Index bound = 0;  // the diagonal and every edge once
  for (int i = 0; i < ni; ++i) {
    const int v = d.interior_vertex[i];
    bound += 1 + (graph.vertex_edge_start[v + 1] - graph.vertex_edge_start[v]);
  }
  d.Aii.resizeNonZeros(std::min<Eigen::Index>(bound, ni + graph.edge_count()));
  int* outer = d.Aii.outerIndexPtr();
  int* inner = d.Aii.innerIndexPtr();
  double* value = d.Aii.valuePtr();
  std::vector<std::pair<int, double>> column;
  int written = 0;
  for (int i = 0; i < ni; ++i) {
    const int v = d.interior_vertex[i];
    column.clear();
    double diagonal = 0.0;
    for (int j = graph.vertex_edge_start[v]; j < graph.vertex_edge_start[v + 1]; ++j) {
      const int e = graph.vertex_edges[j];
      const int other = graph.edge_vertices[e][0] == v ? graph.edge_vertices[e][1] : graph.edge_vertices[e][0];
      diagonal += d.weight[e];
      if (d.index[other] > i)
        column.emplace_back(d.index[other], -d.weight[e]);
      else if (d.index[other] < 0)
        aib.emplace_back(i, d.position_on_loop[other], -d.weight[e]);
    }
    column.emplace_back(i, diagonal);  // the lowest row: first
    outer[i] = written;
    append_column(column, inner, value, written);
  }
  outer[ni] = written;
  d.Aii.data().resize(written);
  d.Aib.setFromTriplets(aib.begin(), aib.end());
  return d;
}

}  // namespace genusmap::uv_internal
