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
};

/// Symmetric positive semi-definite L with L(i,j) = -w_ij, L(i,i) = sum_j w_ij, w_ij = (cot a_ij + cot b_ij) / 2
/// (cotan_edge_weights). Cotangents are a.b / |a x b| with the triangle area floored, so zero-area faces give finite
/// weights. F must be an oriented manifold.
/// @param[in] V  #V by 3 positions; F  #F by 3 faces
Eigen::SparseMatrix<double> cotan_laplacian(const Eigen::Ref<const RowMatrixX3d>& V,
                                            const Eigen::Ref<const RowMatrixX3i>& F, const CotanOptions& options = {});

struct SurfaceGraph;

/// Per edge of `graph`: w = (cot a + cot b) / 2 over the angles opposite it (one for a boundary edge), clamped as in
/// cotan_laplacian. The same weights without assembling a matrix.
std::vector<double> cotan_edge_weights(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                                       const SurfaceGraph& graph, const CotanOptions& options = {});

}  // namespace genusmap
