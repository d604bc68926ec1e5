// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/support_raster.h"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "kernels/ray_scene.h"

namespace plinth {
namespace {

// a mesh built face by face
struct Scene {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  // an axis-aligned quad at height z over [x0, x1] x [y0, y1], facing up: its two faces
  std::vector<int32_t> quad(double x0, double y0, double x1, double y1, double z) {
    const int b = int(v.size());
    v.insert(v.end(), {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}});
    f.emplace_back(b, b + 1, b + 2);
    f.emplace_back(b, b + 2, b + 3);
    return {int32_t(f.size() - 2), int32_t(f.size() - 1)};
  }
  // a vertical wall from (x0, y0) to (x1, y1), z in [z0, z1]
  void wall(double x0, double y0, double x1, double y1, double z0, double z1) {
    const int b = int(v.size());
    v.insert(v.end(), {{x0, y0, z0}, {x1, y1, z0}, {x1, y1, z1}, {x0, y0, z1}});
    f.emplace_back(b, b + 1, b + 2);
    f.emplace_back(b, b + 2, b + 3);
  }
  MatX3d V() const {
    MatX3d m(Eigen::Index(v.size()), 3);
    for (size_t k = 0; k < v.size(); ++k) {
      m.row(Eigen::Index(k)) = v[k].transpose();
    }
    return m;
  }
  MatX3i F() const {
    MatX3i m(Eigen::Index(f.size()), 3);
    for (size_t k = 0; k < f.size(); ++k) {
      m.row(Eigen::Index(k)) = f[k].transpose();
    }
    return m;
  }
};

constexpr double kWindow = 0.012;

// a floor (the patch, finely split so that cells hold several of its faces), a diagonal wall
// standing on it, a mat 5 mm above one corner, a board 10 mm below everything, and a shelf far
// above
struct Room {
  Scene s;
  std::vector<int32_t> patch;
  Room() {
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j) {
        const auto q = s.quad(0.25 * i, 0.25 * j, 0.25 * (i + 1), 0.25 * (j + 1), 0.0);
        patch.insert(patch.end(), q.begin(), q.end());
      }
    }
    s.wall(0.3, 1.9, 1.9, 0.3, -0.5, 1.0);
    s.quad(1.5, 1.5, 1.9, 1.9, 0.005);
    s.quad(-0.5, -0.5, 2.5, 2.5, -0.010);
    s.quad(0.0, 0.0, 2.0, 2.0, 0.4);
  }
};

PlaneFrame floor_plane() {
  PlaneFrame p;
  p.origin = Eigen::Vector3d(1.0, 1.0, 0.0);
  return p;
}

// the ray's answer at uw: the first face from kWindow above the plane down to kWindow below
// (-1: none), and its height
RasterHit ray_answer(const RayScene& rays, const PlaneFrame& plane, const Eigen::Vector2d& uw,
                     double window = kWindow) {
  const Eigen::Vector3d origin =
      plane.origin + uw.x() * plane.u + uw.y() * plane.w + window * plane.n;
  const RayScene::Hit hit = rays.intersect(origin, -plane.n, 2 * window);
  return RasterHit{hit.face, hit.face >= 0 ? window - hit.t : 0.0};
}

TEST(SupportRaster, EveryDecidedPointIsWhereTheRayHits) {
  const Room room;
  const MatX3d V = room.s.V();
  const MatX3i F = room.s.F();
  const RayScene rays(V, F);
  const PlaneFrame plane = floor_plane();
  const SupportRaster raster = build_support_raster(V, F, plane, room.patch, kWindow, 200);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int decided = 0, on_mat = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d uw(u(rng), u(rng));
    const std::optional<RasterHit> known = raster.down_hit(uw);
    if (!known) {
      continue;
    }
    ++decided;
    const RasterHit hit = ray_answer(rays, plane, uw);
    ASSERT_EQ(known->face, hit.face) << uw.transpose();
    EXPECT_NEAR(known->z, hit.z, 1e-6);
    on_mat += std::abs(known->z - 0.005) < 1e-9 ? 1 : 0;
  }
  // nearly all of the floor's extent decides (the mat too, over the floor); not on the wall's
  // line or the faces' edges
  EXPECT_GT(decided, int(20000 * (2.0 * 2.0) / (2.4 * 2.4) * 0.97));
  EXPECT_GT(on_mat, 0);
}

TEST(SupportRaster, RandomCluttersAnswerAsTheRaysDo) {
  // triangles strewn about the plane at heights across and beyond the window, some standing
  // on edge: every decided point is the ray's first face (or its miss)
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(0.0, 0.2), z(-0.02, 0.02), d(-0.01, 0.01);
  Scene s;
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d a(xy(rng), xy(rng), z(rng));
    const int b = int(s.v.size());
    if (k % 10 == 0) {  // vertical
      const Eigen::Vector3d e(d(rng), d(rng), 0);
      s.v.insert(s.v.end(), {a, a + e, a + Eigen::Vector3d(0, 0, 0.008)});
    } else {
      s.v.insert(s.v.end(), {a, a + Eigen::Vector3d(d(rng), d(rng), 0.3 * d(rng)),
                             a + Eigen::Vector3d(d(rng), d(rng), 0.3 * d(rng))});
    }
    s.f.emplace_back(b, b + 1, b + 2);
  }
  const MatX3d V = s.V();
  const MatX3i F = s.F();
  const RayScene rays(V, F);
  PlaneFrame plane;
  plane.origin = Eigen::Vector3d(0.1, 0.1, 0.0);
  const SupportRaster raster = build_support_raster(V, F, plane, {}, kWindow, 64, 16, 0.002);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  int decided = 0, misses = 0, tried = 20000;
  for (int k = 0; k < tried; ++k) {
    const Eigen::Vector2d uw(u(rng), u(rng));
    const std::optional<RasterHit> known = raster.down_hit(uw);
    if (!known) {
      continue;
    }
    ++decided;
    misses += known->face < 0 ? 1 : 0;
    const RasterHit hit = ray_answer(rays, plane, uw);
    ASSERT_EQ(known->face, hit.face) << uw.transpose();
    EXPECT_NEAR(known->z, hit.z, 1e-6);
  }
  EXPECT_GT(decided, tried / 2);
  EXPECT_GT(misses, 0);
  EXPECT_LT(misses, decided);
}

TEST(SupportRaster, WhatIsAndIsNotDecided) {
  const Room room;
  const MatX3d V = room.s.V();
  const MatX3i F = room.s.F();
  const PlaneFrame plane = floor_plane();
  const SupportRaster raster = build_support_raster(V, F, plane, room.patch, kWindow, 200);
  // on the wall's line, on an edge between floor faces, beyond the floor's extent: the rays
  EXPECT_FALSE(raster.down_hit({0.1, 0.1}));
  EXPECT_FALSE(raster.down_hit({-0.5, -0.3}));
  EXPECT_FALSE(raster.down_hit({-1.1, 0.0}));
  // the open floor, above the board below (within the window) and under the shelf (beyond it)
  const std::optional<RasterHit> open = raster.down_hit({-0.6, 0.3});
  ASSERT_TRUE(open);
  EXPECT_GE(open->face, 0);
  EXPECT_NEAR(open->z, 0.0, 1e-12);
  // the mat, over the floor (the edges of the floor faces under it do not matter)
  const std::optional<RasterHit> mat = raster.down_hit({0.8, 0.6});
  ASSERT_TRUE(mat);
  EXPECT_NEAR(mat->z, 0.005, 1e-12);
  // a window that reaches the shelf: the shelf, first
  const SupportRaster tall = build_support_raster(V, F, plane, room.patch, 0.5, 200);
  const std::optional<RasterHit> shelf = tall.down_hit({-0.6, 0.3});
  ASSERT_TRUE(shelf);
  EXPECT_NEAR(shelf->z, 0.4, 1e-12);
}

TEST(SupportRaster, AGapInTheSlabIsAMissAndACrowdedCellDecidesNothing) {
  // two boards with a 10 cm gap between them, a pile of 20 small faces on one
  Scene s;
  const std::vector<int32_t> left = s.quad(0.0, 0.0, 0.45, 1.0, 0.0);
  s.quad(0.55, 0.0, 1.0, 1.0, 0.0);
  for (int k = 0; k < 20; ++k) {
    s.quad(0.1, 0.1, 0.11, 0.11, 0.0002 * (k + 1));
  }
  const MatX3d V = s.V();
  const MatX3i F = s.F();
  const RayScene rays(V, F);
  PlaneFrame plane;
  plane.origin = Eigen::Vector3d(0.5, 0.5, 0.0);
  const SupportRaster raster = build_support_raster(V, F, plane, {}, kWindow, 100);
  const std::optional<RasterHit> gap = raster.down_hit({0.0, 0.0});
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->face, -1);
  EXPECT_EQ(ray_answer(rays, plane, {0.0, 0.0}).face, -1);
  EXPECT_FALSE(raster.down_hit({-0.395, -0.395}));
  // with the left board's extent only, the gap lies off the grid
  const SupportRaster narrow = build_support_raster(V, F, plane, left, kWindow, 100);
  EXPECT_FALSE(narrow.down_hit({0.0, 0.0}));
  EXPECT_TRUE(narrow.down_hit({-0.2, 0.0}));
  // ... unless the extent's points reach over it (as a cluster's bounding rectangle does):
  // then the gap is a certain miss and the right board is met, as the rays find
  const std::array<Eigen::Vector2d, 1> beyond = {Eigen::Vector2d(0.3, 0.1)};
  const SupportRaster widened =
      build_support_raster(V, F, plane, left, kWindow, 100, 16, 0.005, beyond);
  const std::optional<RasterHit> over_gap = widened.down_hit({0.0, 0.0});
  ASSERT_TRUE(over_gap);
  EXPECT_EQ(over_gap->face, -1);
  const std::optional<RasterHit> right = widened.down_hit({0.2, 0.05});
  ASSERT_TRUE(right);
  EXPECT_EQ(right->face, ray_answer(rays, plane, {0.2, 0.05}).face);
  EXPECT_GE(right->face, 0);
  EXPECT_FALSE(widened.down_hit({0.35, 0.05}));  // beyond the points: off the grid
}

TEST(SupportRaster, AFaceFarOffTheGridChangesNothing) {
  // a wall 1e12 m away along the plane (a broken file's vertex): clamped, not overflowed
  Room room;
  room.s.wall(1e12, 0, 1e12 + 1, 1, -1, 1);
  const SupportRaster raster =
      build_support_raster(room.s.V(), room.s.F(), floor_plane(), room.patch, kWindow, 200);
  EXPECT_TRUE(raster.down_hit({-0.6, 0.3}));
}

TEST(SupportRaster, NothingInTheSlabDecidesNothing) {
  // no face within the window (and no extent given): an empty grid
  Scene s;
  s.quad(0, 0, 1, 1, 0.5);
  PlaneFrame plane;
  const SupportRaster raster = build_support_raster(s.V(), s.F(), plane, {}, kWindow);
  EXPECT_FALSE(raster.down_hit({0.5, 0.5}));
  EXPECT_EQ(raster.clean_cells(), 0);
}

}  // namespace
}  // namespace plinth
