#pragma once
// Internal: disjoint sets over 0..n-1 with path halving; the root of a set is its smallest element, so numbering
// sets by their roots follows the input order.

#include <algorithm>
#include <numeric>
#include <vector>

namespace genusmap {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

}  // namespace genusmap
