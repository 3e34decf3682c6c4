#pragma once
/// @file cotan_laplacian.h
/// The cotangent Laplacian, robust to obtuse and near-degenerate triangles.

#include <Eigen/Sparse>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

struct CotanOptions {
  double min_weight = 1e-8;  ///< edge weights are clamped to at least this times the mean |weight|: with negative
                             ///< (obtuse) weights a harmonic field can have spurious extrema, so they are clamped
  bool exact = false;        ///< no clamping and no area floor (only |a x b| >= 1e-300): the conformal structure
                             ///< itself, negative where angles are obtuse (conformal maps, boundary first flattening)
};

/// Symmetric positive semi-definite L with L(i,j) = -w_ij, L(i,i) = sum_j w_ij, w_ij = (cot a_ij + cot b_ij) / 2
/// (cotan_edge_weights). Cotangents are a.b / |a x b| with the triangle area floored, so zero-area faces give finite
/// weights (with options.exact only |a x b| >= 1e-300 is kept). F must be an oriented manifold.
/// @param[in] V  #V by 3 positions; F  #F by 3 faces
Eigen::SparseMatrix<double> cotan_laplacian(const Eigen::Ref<const RowMatrixX3d>& V,
                                            const Eigen::Ref<const RowMatrixX3i>& F, const CotanOptions& options = {});

struct SurfaceGraph;

/// Per edge of `graph`: w = (cot a + cot b) / 2 over the angles opposite it (one for a boundary edge), clamped as in
/// cotan_laplacian unless options.exact. The same weights without assembling a matrix. If angle_sum is given it
/// receives every vertex's sum of corner angles.
std::vector<double> cotan_edge_weights(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const CotanOptions& options = {},
                                       Eigen::VectorXd* angle_sum = nullptr);

/// A Laplacian L(i,j) = -w_ij, L(i,i) = sum_j w_ij with Dirichlet conditions on some vertices, split into the blocks a
/// solve needs: free x free (its lower triangle only: all the sparse solvers read) and free x fixed. The free values
/// of L x = 0 with x = g on the fixed vertices solve A_ff x_f = -A_fx g.
struct DirichletLaplacian {
  std::vector<int> index;           ///< per vertex: its free unknown, or -1 if fixed
  std::vector<int> free_vertex;     ///< per free unknown: the vertex (increasing)
  std::vector<int> fixed_position;  ///< per vertex: its position in `fixed` (the last one if listed twice), or -1
  Eigen::SparseMatrix<double> Aff;  ///< free x free, lower triangle
  Eigen::SparseMatrix<double> Afx;  ///< free x fixed (columns as listed in `fixed`)
  int free_count() const { return static_cast<int>(free_vertex.size()); }
};

/// @param[in] weight  per edge of graph (e.g. cotan_edge_weights); fixed  vertices with Dirichlet conditions
/// Written straight into compressed columns (no triplets): these systems are assembled once per solve.
DirichletLaplacian dirichlet_laplacian(const SurfaceGraph& graph, const std::vector<double>& weight,
                                       const std::vector<int>& fixed);

}  // namespace genusmap
