// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/spatial_partition.h"

#include <algorithm>
#include <array>
#include <limits>

#include "kernels/parallel_for.h"

namespace plinth {
namespace {

// a point with its id, kept together so the splits walk contiguous memory
struct Item {
  std::array<double, 3> p;
  int32_t id;
};

// a split of the tree: a point goes right when (p[axis], id) is not below (value, id)
struct Split {
  size_t axis = 0;
  double value = std::numeric_limits<double>::infinity();  // (no items: everything left)
  int32_t id = 0;
};

// the splits of node `node` and below over items[lo, hi): the median along the longest side of
// their box, ties by id; nodes in heap order (children 2 node + 1 and 2 node + 2)
void build(std::vector<Item>& items, size_t lo, size_t hi, size_t node,
           std::vector<Split>& splits) {
  if (node >= splits.size() || hi - lo < 2) {
    return;
  }
  // the longest side of this group's box
  std::array<double, 3> bmin = items[lo].p, bmax = items[lo].p;
  for (size_t k = lo; k < hi; ++k) {
    for (size_t d = 0; d < 3; ++d) {
      bmin[d] = std::min(bmin[d], items[k].p[d]);
      bmax[d] = std::max(bmax[d], items[k].p[d]);
    }
  }
  size_t axis = 0;
  for (size_t d = 1; d < 3; ++d) {
    if (bmax[d] - bmin[d] > bmax[axis] - bmin[axis]) {
      axis = d;
    }
  }
  // the median along it
  const size_t mid = lo + (hi - lo) / 2;
  std::nth_element(items.begin() + std::ptrdiff_t(lo), items.begin() + std::ptrdiff_t(mid),
                   items.begin() + std::ptrdiff_t(hi), [axis](const Item& a, const Item& b) {
                     return a.p[axis] != b.p[axis] ? a.p[axis] < b.p[axis] : a.id < b.id;
                   });
  splits[node] = {axis, items[mid].p[axis], items[mid].id};
  build(items, lo, mid, 2 * node + 1, splits);
  build(items, mid, hi, 2 * node + 2, splits);
}

}  // namespace

std::vector<int32_t> spatial_partition(const MatX3d& P, int parts) {
  const size_t n = size_t(P.rows());
  std::vector<int32_t> out(n, 0);
  if (parts <= 1 || n == 0) {
    return out;
  }
  // the sample the splits are chosen on: every stride-th point, about 2,048 a part
  const size_t stride = std::max<size_t>(1, n / (2048 * size_t(parts)));
  std::vector<Item> items;
  items.reserve(n / stride + 1);
  for (size_t i = 0; i < n; i += stride) {
    items.push_back(
        {{P(Eigen::Index(i), 0), P(Eigen::Index(i), 1), P(Eigen::Index(i), 2)}, int32_t(i)});
  }
  std::vector<Split> splits(size_t(parts) - 1);
  build(items, 0, items.size(), 0, splits);

  // each point down the tree to its leaf, in parallel
  parallel_for_ranges(size_t(0), n, size_t(8192), [&](const IndexRange<size_t>& range) {
    for (size_t i = range.begin(); i < range.end(); ++i) {
      size_t node = 0;
      while (node < splits.size()) {
        const Split& s = splits[node];
        const double v = P(Eigen::Index(i), Eigen::Index(s.axis));
        const bool right = v != s.value ? v > s.value : int32_t(i) >= s.id;
        node = 2 * node + (right ? 2 : 1);
      }
      out[i] = int32_t(node - splits.size());
    }
  });
  return out;
}

}  // namespace plinth
