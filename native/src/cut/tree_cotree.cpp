#include "genusmap/cut/tree_cotree.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/kruskal_min_spanning_tree.hpp>

#include "genusmap/cut/boundary_linking.h"

namespace genusmap {

std::vector<char> tree_cotree_cut(const SurfaceGraph& graph, const std::vector<char>& blocked) {
  using Dual = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                     boost::property<boost::edge_weight_t, double, boost::property<boost::edge_index_t, int>>>;
  Dual dual(static_cast<size_t>(graph.face_count));
  double longest = 0.0;
  for (double l : graph.edge_length) longest = std::max(longest, l);
  for (int e = 0; e < graph.edge_count(); ++e) {
    if (graph.is_boundary(e)) continue;
    // minimum spanning tree of (longest - length): the tree crosses long edges; blocked edges are crossed first
    const double w = blocked[e] ? -1.0 : longest - graph.edge_length[e];
    boost::add_edge(graph.edge_faces[e][0], graph.edge_faces[e][1], Dual::edge_property_type(w, e), dual);
  }
  std::vector<boost::graph_traits<Dual>::edge_descriptor> tree;
  boost::kruskal_minimum_spanning_tree(dual, std::back_inserter(tree));
  std::vector<char> crossed(static_cast<size_t>(graph.edge_count()), 0);
  auto index = boost::get(boost::edge_index, dual);
  for (const auto& d : tree) crossed[index[d]] = 1;
  std::vector<char> seam(static_cast<size_t>(graph.edge_count()), 0);
  for (int e = 0; e < graph.edge_count(); ++e) seam[e] = !graph.is_boundary(e) && !crossed[e];
  prune_dangling_seams(graph, seam);
  return seam;
}

}  // namespace genusmap
