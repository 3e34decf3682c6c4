#include "genusmap/cut/tree_cotree.h"

#include <algorithm>
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/kruskal_min_spanning_tree.hpp>

#include "genusmap/cut/boundary_linking.h"

namespace genusmap {

std::vector<char> tree_cotree_cut(const SurfaceGraph& graph, const std::vector<char>& blocked) {
  using Dual =
      boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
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
  const std::vector<char> uncrossed = seam;  // the primal tree plus one edge per handle (the cotree)
  prune_dangling_seams(graph, seam);
  // A closed genus-0 surface has no cotree edge, so the pruned cut graph is empty, yet it still needs a cut to open
  // into a disk: any simple path does, and two edges of the primal tree at one vertex are the shortest one that
  // leaves a triangle mesh (a single cut edge would leave a two-edge boundary).
  bool closed = true;
  for (int e = 0; e < graph.edge_count() && closed; ++e) closed = !graph.is_boundary(e);
  if (closed && std::find(seam.begin(), seam.end(), 1) == seam.end()) {
    for (int v = 0; v < graph.vertex_count; ++v) {
      std::vector<int> ends;
      for (int k = graph.vertex_edge_start[v]; k < graph.vertex_edge_start[v + 1] && ends.size() < 2; ++k) {
        const int e = graph.vertex_edges[k];
        if (uncrossed[e] && !blocked[e]) ends.push_back(e);
      }
      if (ends.size() == 2) {
        seam[ends[0]] = seam[ends[1]] = 1;
        break;
      }
    }
  }
  return seam;
}

}  // namespace genusmap
