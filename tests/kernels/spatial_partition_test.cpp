// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/spatial_partition.h"

#include <gtest/gtest.h>

#include <random>

namespace plinth {
namespace {

TEST(SpatialPartition, EqualCompactParts) {
  // points on a 4 x 1 x 1 slab: four parts cut across its length
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  MatX3d P(4000, 3);
  for (int i = 0; i < 4000; ++i) {
    P.row(i) << 4 * u(rng), u(rng), u(rng);
  }
  const std::vector<int32_t> part = spatial_partition(P, 4);
  std::vector<int> count(4, 0);
  std::vector<double> lo(4, 1e9), hi(4, -1e9);
  for (int i = 0; i < 4000; ++i) {
    ASSERT_GE(part[size_t(i)], 0);
    ASSERT_LT(part[size_t(i)], 4);
    ++count[size_t(part[size_t(i)])];
    lo[size_t(part[size_t(i)])] = std::min(lo[size_t(part[size_t(i)])], P(i, 0));
    hi[size_t(part[size_t(i)])] = std::max(hi[size_t(part[size_t(i)])], P(i, 0));
  }
  for (int p = 0; p < 4; ++p) {
    EXPECT_EQ(count[size_t(p)], 1000);
    EXPECT_LT(hi[size_t(p)] - lo[size_t(p)], 1.2);  // about a quarter of the length each
  }
  EXPECT_EQ(spatial_partition(P, 4), part);  // the same every time
  EXPECT_EQ(spatial_partition(P, 1), std::vector<int32_t>(4000, 0));
}

TEST(SpatialPartition, SampledSplitsGiveNearlyEqualCompactParts) {
  // 200,000 points on an 8 x 1 x 1 slab: more than the sample, so the splits are chosen on
  // every 12th point; eight parts cut across the length, each within 10% of an eighth (the
  // sampled medians' error is about 2% of a part)
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 200000;
  MatX3d P(n, 3);
  for (int i = 0; i < n; ++i) {
    P.row(i) << 8 * u(rng), u(rng), u(rng);
  }
  const std::vector<int32_t> part = spatial_partition(P, 8);
  std::vector<int> count(8, 0);
  std::vector<double> lo(8, 1e9), hi(8, -1e9);
  for (int i = 0; i < n; ++i) {
    const size_t p = size_t(part[size_t(i)]);
    ASSERT_LT(p, 8u);
    ++count[p];
    lo[p] = std::min(lo[p], P(i, 0));
    hi[p] = std::max(hi[p], P(i, 0));
  }
  for (size_t p = 0; p < 8; ++p) {
    EXPECT_NEAR(count[p], n / 8, 0.1 * n / 8) << p;
    EXPECT_LT(hi[p] - lo[p], 1.1) << p;  // about an eighth of the length each
  }
  EXPECT_EQ(spatial_partition(P, 8), part);
}

}  // namespace
}  // namespace plinth
