#include "genusmap/morph/part_pairing.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/maximum_weighted_matching.hpp>
#include <cmath>
#include <stdexcept>

namespace genusmap {
namespace {

/// Weights are integers: the matching's dual variables halve them, which floating-point weights would round.
constexpr double kWeightScale = 1e9;

}  // namespace

std::vector<std::array<int, 2>> pair_by_cost(const Eigen::MatrixXd& cost, double max_cost) {
  if (!(max_cost > 0.0) || !std::isfinite(max_cost))
    throw std::invalid_argument("pair_by_cost: the largest cost of a pair must be positive and finite");
  if (!cost.allFinite()) throw std::invalid_argument("pair_by_cost: every cost must be finite");
  using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                      boost::property<boost::edge_weight_t, long long>>;
  const auto rows = static_cast<int>(cost.rows()), columns = static_cast<int>(cost.cols());
  Graph graph(static_cast<size_t>(rows + columns));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < columns; ++j)
      if (cost(i, j) < max_cost) {
        const double gain = (max_cost - std::max(cost(i, j), 0.0)) / max_cost;
        boost::add_edge(i, rows + j, std::max(1LL, std::llround(gain * kWeightScale)), graph);
      }
  std::vector<std::array<int, 2>> pairs;
  // without an edge the matcher's dual variables start at twice the weight type's minimum, which overflows
  if (boost::num_edges(graph) == 0) return pairs;
  std::vector<boost::graph_traits<Graph>::vertex_descriptor> mate(static_cast<size_t>(rows + columns));
  boost::maximum_weighted_matching(graph, mate.data());
  for (int i = 0; i < rows; ++i) {
    const auto partner = mate[static_cast<size_t>(i)];
    if (partner != boost::graph_traits<Graph>::null_vertex()) pairs.push_back({i, static_cast<int>(partner) - rows});
  }
  return pairs;
}

}  // namespace genusmap
