// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/spatial_partition.h"

#include <algorithm>
#include <numeric>

#include "kernels/parallel_for.h"

namespace plinth {
namespace {

// split ids[lo, hi) into `parts` groups numbered from `first`
void split(const MatX3d& P, std::vector<int32_t>& ids, size_t lo, size_t hi, int parts, int first,
           std::vector<int32_t>& out) {
  if (parts <= 1 || hi - lo < 2) {
    for (size_t k = lo; k < hi; ++k) {
      out[size_t(ids[k])] = first;
    }
    return;
  }
  // the longest side of this group's box
  Eigen::RowVector3d bmin = P.row(ids[lo]), bmax = P.row(ids[lo]);
  for (size_t k = lo; k < hi; ++k) {
    bmin = bmin.cwiseMin(P.row(ids[k]));
    bmax = bmax.cwiseMax(P.row(ids[k]));
  }
  Eigen::Index axis;
  (bmax - bmin).maxCoeff(&axis);

  // median along it, ties by id so the split is the same everywhere
  const size_t mid = lo + (hi - lo) / 2;
  std::nth_element(ids.begin() + std::ptrdiff_t(lo), ids.begin() + std::ptrdiff_t(mid),
                   ids.begin() + std::ptrdiff_t(hi), [&](int32_t a, int32_t b) {
                     const double pa = P(a, axis), pb = P(b, axis);
                     return pa != pb ? pa < pb : a < b;
                   });
  // the two halves at once: they own disjoint ranges of ids
  parallel_for(0, 2, [&](int half) {
    if (half == 0) {
      split(P, ids, lo, mid, parts / 2, first, out);
    } else {
      split(P, ids, mid, hi, parts / 2, first + parts / 2, out);
    }
  });
}

}  // namespace

std::vector<int32_t> spatial_partition(const MatX3d& P, int parts) {
  std::vector<int32_t> out(size_t(P.rows()), 0);
  std::vector<int32_t> ids(size_t(P.rows()));
  std::iota(ids.begin(), ids.end(), 0);
  split(P, ids, 0, ids.size(), std::max(1, parts), 0, out);
  return out;
}

}  // namespace plinth
