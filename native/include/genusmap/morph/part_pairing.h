#pragma once
/// @file part_pairing.h
/// Which handles of a morph's source correspond to which of its target: an optimal assignment of two sets by cost,
/// where a member may also stay unpaired (the morph then closes or opens its handle on its own).

#include <array>
#include <vector>

#include "genusmap/common/types.h"

namespace genusmap {

/// The pairs (row, column) of `cost` (rows: source members, columns: target members) with each row and each column
/// in at most one pair, only pairs of cost below `max_cost`, that maximise the sum of (max_cost - cost): as many
/// pairs as the threshold allows, and among those the cheapest (a maximum weighted matching of the bipartite
/// graph, Boost Graph). Sorted by row. Throws std::invalid_argument for a cost that is not finite or a max_cost that
/// is not positive.
std::vector<std::array<int, 2>> pair_by_cost(const Eigen::MatrixXd& cost, double max_cost);

}  // namespace genusmap
