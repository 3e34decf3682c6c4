#include "genusmap/topology/edge_homology.h"

#include <algorithm>
#include <stdexcept>

namespace genusmap {

namespace {

// Breadth-first spanning tree of the vertices: per edge 1 if it is a tree edge.
std::vector<char> vertex_tree(const SurfaceGraph& g) {
  std::vector<char> tree(static_cast<size_t>(g.edge_count()), 0), seen(static_cast<size_t>(g.vertex_count), 0);
  std::vector<int> queue{0};
  seen[0] = 1;
  for (size_t q = 0; q < queue.size(); ++q) {
    const int v = queue[q];
    for (int k = g.vertex_edge_start[v]; k < g.vertex_edge_start[v + 1]; ++k) {
      const int e = g.vertex_edges[k], w = g.other_vertex(e, v);
      if (seen[w]) continue;
      seen[w] = 1;
      tree[e] = 1;
      queue.push_back(w);
    }
  }
  if (static_cast<int>(queue.size()) != g.vertex_count)
    throw std::invalid_argument("edge homology needs a connected surface");
  return tree;
}

}  // namespace

EdgeHomology edge_homology(const SurfaceGraph& g) {
  if (g.vertex_count == 0 || g.face_count == 0) throw std::invalid_argument("edge homology needs a surface");
  for (int e = 0; e < g.edge_count(); ++e)
    if (g.is_boundary(e)) throw std::invalid_argument("edge homology needs a closed surface");
  const std::vector<char> tree = vertex_tree(g);
  // the face tree across the other edges, breadth first from face 0: per face the edge to its parent
  std::vector<int> parent_edge(static_cast<size_t>(g.face_count), -1), order{0};
  std::vector<char> seen(static_cast<size_t>(g.face_count), 0), dual(static_cast<size_t>(g.edge_count()), 0);
  seen[0] = 1;
  for (size_t q = 0; q < order.size(); ++q) {
    const int f = order[q];
    for (int e : g.face_edges[f]) {
      const int h = g.other_face(e, f);
      if (tree[e] || seen[h]) continue;
      seen[h] = 1;
      dual[e] = 1;
      parent_edge[h] = e;
      order.push_back(h);
    }
  }
  EdgeHomology out;
  std::vector<int> generators;
  for (int e = 0; e < g.edge_count(); ++e)
    if (!tree[e] && !dual[e]) generators.push_back(e);
  if (generators.size() % 2 != 0 || static_cast<int>(order.size()) != g.face_count)
    throw std::invalid_argument("edge homology needs a connected orientable surface");
  out.genus = static_cast<int>(generators.size()) / 2;
  out.words = std::max(1, (2 * out.genus + 63) / 64);
  const size_t w = static_cast<size_t>(out.words);
  out.bits.assign(static_cast<size_t>(g.edge_count()) * w, 0);
  for (size_t i = 0; i < generators.size(); ++i)
    out.bits[static_cast<size_t>(generators[i]) * w + i / 64] |= uint64_t{1} << (i % 64);
  for (size_t q = order.size(); q-- > 1;) {  // leaves first: the face's other edges are known
    const int f = order[q], up = parent_edge[f];
    uint64_t* target = out.bits.data() + static_cast<size_t>(up) * w;
    for (int e : g.face_edges[f]) {
      if (e == up) continue;
      const uint64_t* source = out.of(e);
      for (size_t k = 0; k < w; ++k) target[k] ^= source[k];
    }
  }
  return out;
}

HomologySpan::HomologySpan(const SurfaceGraph& graph, const EdgeHomology& homology) : g_(&graph), h_(&homology) {
  if (homology.bits.size() != static_cast<size_t>(graph.edge_count()) * static_cast<size_t>(homology.words))
    throw std::invalid_argument("the edge homology is not the graph's");
  clear();
}

void HomologySpan::clear() {
  span_ = Z2Basis();
  parent_.assign(static_cast<size_t>(g_->vertex_count), -1);
  potential_.assign(static_cast<size_t>(g_->vertex_count) * static_cast<size_t>(h_->words), 0);
  members_.assign(static_cast<size_t>(g_->vertex_count), {});
  cycles_ = 0;
}

bool HomologySpan::Z2Basis::reduce(std::vector<uint64_t>& v) const {
  for (size_t i = 0; i < vectors.size(); ++i) {
    const int p = pivots[i];
    if (!((v[static_cast<size_t>(p / 64)] >> (p % 64)) & 1)) continue;
    for (size_t k = 0; k < v.size(); ++k) v[k] ^= vectors[i][k];
  }
  return std::all_of(v.begin(), v.end(), [](uint64_t x) { return x == 0; });
}

bool HomologySpan::Z2Basis::insert(std::vector<uint64_t> v) {
  if (reduce(v)) return false;
  size_t word = 0;
  while (v[word] == 0) ++word;
  const int p = static_cast<int>(word * 64) + __builtin_ctzll(v[word]);
  for (std::vector<uint64_t>& b : vectors)  // keep the basis reduced: no other vector has the new pivot
    if ((b[word] >> (p % 64)) & 1)
      for (size_t k = 0; k < v.size(); ++k) b[k] ^= v[k];
  vectors.push_back(std::move(v));
  pivots.push_back(p);
  return true;
}

void HomologySpan::join(int a, int b, int edge) {
  const size_t w = static_cast<size_t>(h_->words);
  for (int v : {a, b})
    if (parent_[v] < 0) {
      parent_[v] = v;
      members_[v] = {v};
    }
  int ra = parent_[a], rb = parent_[b];
  const uint64_t* e = h_->of(edge);
  if (ra == rb) {  // the edge closes a cycle of L: root -> a, the edge, b -> root
    std::vector<uint64_t> cycle(w);
    const uint64_t *pa = potential(a), *pb = potential(b);
    for (size_t k = 0; k < w; ++k) cycle[k] = pa[k] ^ e[k] ^ pb[k];
    span_.insert(std::move(cycle));
    ++cycles_;
    return;
  }
  // The smaller tree hangs from the larger one by the edge: its vertices' paths now start at the larger root.
  if (members_[ra].size() < members_[rb].size()) {
    std::swap(a, b);
    std::swap(ra, rb);
  }
  std::vector<uint64_t> shift(w);
  const uint64_t *pa = potential(a), *pb = potential(b);
  for (size_t k = 0; k < w; ++k) shift[k] = pa[k] ^ e[k] ^ pb[k];
  for (int v : members_[rb]) {
    uint64_t* pv = potential(v);
    for (size_t k = 0; k < w; ++k) pv[k] ^= shift[k];
    parent_[v] = ra;
  }
  members_[ra].insert(members_[ra].end(), members_[rb].begin(), members_[rb].end());
  members_[rb].clear();
  members_[rb].shrink_to_fit();
}

void HomologySpan::add(const std::vector<int>& edges) {
  for (int e : edges) join(g_->edge_vertices[e][0], g_->edge_vertices[e][1], e);
}

bool HomologySpan::spans(const std::vector<int>& edges) const {
  std::vector<uint64_t> v(static_cast<size_t>(h_->words), 0);
  for (int e : edges) {
    const uint64_t* c = h_->of(e);
    for (size_t k = 0; k < v.size(); ++k) v[k] ^= c[k];
  }
  return span_.reduce(v);
}

bool HomologySpan::keeps_parts(const std::vector<int>& cycle, const std::vector<int>& edges) const {
  const size_t w = static_cast<size_t>(h_->words);
  size_t start = cycle.size();
  for (size_t i = 0; i < cycle.size() && start == cycle.size(); ++i)
    if (parent_[cycle[i]] >= 0) start = i;
  if (start == cycle.size()) return !spans(edges);
  // The L trees the path reaches, joined by its arcs as it goes: per tree root its representative and the class of
  // the path from the representative's root to its own.
  std::vector<int> roots;
  std::vector<int> rep;
  std::vector<std::vector<uint64_t>> offset;
  auto local = [&](int root) {
    const size_t i = static_cast<size_t>(std::find(roots.begin(), roots.end(), root) - roots.begin());
    if (i == roots.size()) {
      roots.push_back(root);
      rep.push_back(static_cast<int>(i));
      offset.emplace_back(w, 0);
    }
    return static_cast<int>(i);
  };
  // the class of the path from vertex v's representative root to v, and that representative
  auto reach = [&](int v, std::vector<uint64_t>& cls) {
    int i = local(parent_[v]);
    const uint64_t* p = potential_.data() + static_cast<size_t>(v) * w;
    for (size_t k = 0; k < w; ++k) cls[k] = p[k];
    while (rep[i] != i) {
      for (size_t k = 0; k < w; ++k) cls[k] ^= offset[i][k];
      i = rep[i];
    }
    return i;
  };
  Z2Basis closed;  // the classes of the cycles closed so far, reduced against the span
  std::vector<uint64_t> arc(w, 0), from(w), to(w);
  int at = cycle[start];
  const size_t n = cycle.size();
  for (size_t step = 0; step < n; ++step) {
    const size_t i = (start + step) % n;
    const uint64_t* c = h_->of(edges[i]);
    for (size_t k = 0; k < w; ++k) arc[k] ^= c[k];
    const int next = cycle[(i + 1) % n];
    if (parent_[next] < 0) continue;  // the arc goes on through vertices off L
    const int a = reach(at, from), b = reach(next, to);
    std::vector<uint64_t> through(w);  // a's representative -> at, the arc, next -> b's representative
    for (size_t k = 0; k < w; ++k) through[k] = from[k] ^ arc[k] ^ to[k];
    if (a != b) {
      rep[b] = a;
      offset[b] = std::move(through);
    } else {
      // independent of L's cycles and of the other new ones (closed's vectors have no pivot of the span's)
      if (span_.reduce(through) || !closed.insert(std::move(through))) return false;
    }
    std::fill(arc.begin(), arc.end(), 0);
    at = next;
  }
  return true;
}

}  // namespace genusmap
