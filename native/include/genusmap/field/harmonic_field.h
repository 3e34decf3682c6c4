#pragma once
/// @file harmonic_field.h
/// Harmonic scalar fields on a surface (cotangent Laplacian, Dirichlet values at chosen vertices, natural boundary
/// elsewhere): Lee et al.'s f = 0 at a source and 1 at a sink.

#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// Solves L f = 0 at free vertices with f(constrained[i]) = values[i].
/// @param[in] V, F  one connected, oriented manifold component
/// @return #V field values
Eigen::VectorXd harmonic_field(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const std::vector<int>& constrained, const std::vector<double>& values);

struct SurfaceGraph;

/// The same field, given the surface's edge graph (the overload above builds it): callers that already have the
/// graph save building it again.
/// @param[out] elimination_rank  if given: per vertex, the step at which the field's factorization eliminated it (the
///             constrained vertices ranked after every free one; empty if the solver does not say). Later systems on
///             the same surface's vertices (a cut of it: a chart's interior) can order their factorization by it
///             (ranked_order) instead of computing a fill-reducing order of their own.
Eigen::VectorXd harmonic_field(const Eigen::Ref<const RowMatrixX3d>& V, const Eigen::Ref<const RowMatrixX3i>& F,
                               const SurfaceGraph& graph, const std::vector<int>& constrained,
                               const std::vector<double>& values, std::vector<int>* elimination_rank = nullptr);

}  // namespace genusmap
