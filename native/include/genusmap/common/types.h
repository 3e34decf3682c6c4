#pragma once
/// @file types.h
/// Array types at the library's boundary. Row-major so that numpy's C-contiguous (n,3) arrays map without copies.

#include <Eigen/Core>

namespace genusmap {

using RowMatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  ///< #V by 3 positions
using RowMatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;     ///< #F by 3 vertex indices
using RowMatrixX2d = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;  ///< #V by 2 UV coordinates
using RowMatrixX2i = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>;     ///< #pairs by 2 index pairs
using VectorXi = Eigen::VectorXi;

}  // namespace genusmap
