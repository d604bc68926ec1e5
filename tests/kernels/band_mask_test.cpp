// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/band_mask.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/kernels/test_meshes.h"

namespace plinth {
namespace {

// a square pyramid: base corners (±1, ±1, 0), apex (0, 0, 1), wound outward
void pyramid(MatX3d& V, MatX3i& F) {
  V.resize(5, 3);
  V << -1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0, 0, 0, 1;
  F.resize(6, 3);
  F << 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0, 4, 0, 2, 1, 0, 3, 2;
}

// the plane z = 0 with u = x, w = y
PlaneFrame ground() {
  PlaneFrame plane;
  plane.origin = Eigen::Vector3d::Zero();
  plane.u = Eigen::Vector3d::UnitX();
  plane.w = Eigen::Vector3d::UnitY();
  plane.n = Eigen::Vector3d::UnitZ();
  return plane;
}

TEST(BandMask, APyramidsBandIsTheRingBetweenTwoSquares) {
  MatX3d V;
  MatX3i F;
  pyramid(V, F);
  // the sides lie between heights 0.5 and 0.75 where max(|x|, |y|) is between 0.25 and 0.5
  const BandMask mask = band_mask(V, F, ground(), 0.5, 0.75, 64);
  EXPECT_GT(mask.marked_cells(), 0);
  for (const double r : {0.27, 0.3, 0.4, 0.48}) {
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, -1),
                                     Eigen::Vector2d(-1, 0.5), Eigen::Vector2d(1, 1)}) {
      EXPECT_TRUE(mask.marked(r * d)) << r << " " << d.transpose();
    }
  }
  // the apex above the band and the base below it leave the middle and the outside unmarked
  EXPECT_FALSE(mask.marked(Eigen::Vector2d(0, 0)));
  EXPECT_FALSE(mask.marked(Eigen::Vector2d(0.1, -0.15)));
  EXPECT_FALSE(mask.marked(Eigen::Vector2d(0.9, 0)));
  EXPECT_FALSE(mask.marked(Eigen::Vector2d(0, -1.5)));
}

TEST(BandMask, EveryPointOfTheSurfaceInTheBandIsMarked) {
  MatX3d V;
  MatX3i F;
  pyramid(V, F);
  // a tilted plane through the pyramid: its sides cross the band at every slant
  PlaneFrame plane;
  plane.origin = Eigen::Vector3d(0.1, -0.2, 0.3);
  plane.n = Eigen::Vector3d(0.3, 0.2, 1).normalized();
  plane.u = plane.n.cross(Eigen::Vector3d::UnitY()).normalized();
  plane.w = plane.n.cross(plane.u);
  const double lo = 0.05, hi = 0.2;
  const BandMask mask = band_mask(V, F, plane, lo, hi, 32);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  int64_t in_band = 0;
  for (int k = 0; k < 20000; ++k) {
    // a point on a random face
    const Eigen::Index f = Eigen::Index(rng() % uint32_t(F.rows()));
    double a = unit(rng), b = unit(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const Eigen::Vector3d p = V.row(F(f, 0)).transpose() +
                              a * (V.row(F(f, 1)) - V.row(F(f, 0))).transpose() +
                              b * (V.row(F(f, 2)) - V.row(F(f, 0))).transpose();
    const Eigen::Vector3d d = p - plane.origin;
    const double z = d.dot(plane.n);
    if (z >= lo && z <= hi) {
      ++in_band;
      ASSERT_TRUE(mask.marked(Eigen::Vector2d(d.dot(plane.u), d.dot(plane.w)))) << p.transpose();
    }
  }
  EXPECT_GT(in_band, 1000);
}

TEST(BandMask, NothingReachesABandBeyondTheSurface) {
  MatX3d V;
  MatX3i F;
  test::unit_cube(V, F);
  // beyond the cube's top face along its outward normal: no part of the cube
  PlaneFrame top = ground();
  top.origin = Eigen::Vector3d(0.5, 0.5, 1);
  const BandMask mask = band_mask(V, F, top, 0.01, 0.1);
  EXPECT_EQ(mask.marked_cells(), 0);
  EXPECT_FALSE(mask.marked(Eigen::Vector2d(0, 0)));
  // below it, the side walls: seen edge-on, along the square's border only
  const BandMask walls = band_mask(V, F, top, -0.5, -0.4, 16);
  EXPECT_TRUE(walls.marked(Eigen::Vector2d(0.5, 0)));
  EXPECT_TRUE(walls.marked(Eigen::Vector2d(-0.49, 0.2)));
  EXPECT_FALSE(walls.marked(Eigen::Vector2d(0, 0)));
  // and a band upside down marks nothing
  EXPECT_EQ(band_mask(V, F, top, -0.4, -0.5).marked_cells(), 0);
}

}  // namespace
}  // namespace plinth
