// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/support_raster.h"

#include <gtest/gtest.h>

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

TEST(SupportRaster, EveryDecidedPointIsWhereTheRayHits) {
  const Room room;
  const MatX3d V = room.s.V();
  const MatX3i F = room.s.F();
  const RayScene rays(V, F);
  const PlaneFrame plane = floor_plane();
  const SupportRaster raster = build_support_raster(V, F, plane, room.patch, kWindow, 200);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  int decided = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d uw(u(rng), u(rng));
    const std::optional<RasterHit> known = raster.down_hit(uw);
    if (!known) {
      continue;
    }
    ++decided;
    const Eigen::Vector3d origin =
        plane.origin + uw.x() * plane.u + uw.y() * plane.w + kWindow * plane.n;
    const RayScene::Hit hit = rays.intersect(origin, -plane.n, 2 * kWindow);
    ASSERT_EQ(known->face, hit.face) << uw.transpose();
    EXPECT_NEAR(known->z, kWindow - hit.t, 1e-6);
  }
  // most of the floor decides: not under the mat, beside the wall or beyond the floor
  EXPECT_GT(decided, 20000 * 0.55);
}

TEST(SupportRaster, NothingIsDecidedWhereSomethingElseReachesTheSlab) {
  const Room room;
  const MatX3d V = room.s.V();
  const MatX3i F = room.s.F();
  const PlaneFrame plane = floor_plane();
  const SupportRaster raster = build_support_raster(V, F, plane, room.patch, kWindow, 200);
  // under the mat, on the wall's line, beyond the floor, on an edge between floor faces
  EXPECT_FALSE(raster.down_hit({0.7, 0.7}));
  EXPECT_FALSE(raster.down_hit({0.1, 0.1}));
  EXPECT_FALSE(raster.down_hit({1.1, 0.0}));
  EXPECT_FALSE(raster.down_hit({-0.5, -0.5}));
  // the open floor, the board below and the shelf above leaving it alone
  const std::optional<RasterHit> open = raster.down_hit({-0.6, 0.3});
  ASSERT_TRUE(open);
  EXPECT_NEAR(open->z, 0.0, 1e-12);
  // a window that reaches the shelf: nothing decides
  const SupportRaster tall = build_support_raster(V, F, plane, room.patch, 0.5, 200);
  EXPECT_FALSE(tall.down_hit({-0.6, 0.3}));
  EXPECT_EQ(tall.clean_cells(), 0);
}

TEST(SupportRaster, AFaceBelowThePatchIsMetOnlyAfterIt) {
  // the board 10 mm below lies within the window but under the floor: it keeps no cell from
  // deciding; raised 2 mm above the floor's lowest point, it does
  Room room;
  const MatX3d V = room.s.V();
  const MatX3i F = room.s.F();
  const SupportRaster below = build_support_raster(V, F, floor_plane(), room.patch, kWindow, 200);
  EXPECT_TRUE(below.down_hit({-0.6, 0.3}));
  Scene raised = room.s;
  raised.quad(0.3, 1.2, 0.5, 1.4, 0.002);
  const SupportRaster above =
      build_support_raster(raised.V(), raised.F(), floor_plane(), room.patch, kWindow, 200);
  EXPECT_FALSE(above.down_hit({-0.6, 0.3}));
  EXPECT_TRUE(above.down_hit({-0.6, -0.3}));
}

TEST(SupportRaster, AFaceFarOffTheGridChangesNothing) {
  // a wall 1e12 m away along the plane (a broken file's vertex): clamped, not overflowed
  Room room;
  room.s.wall(1e12, 0, 1e12 + 1, 1, -1, 1);
  const SupportRaster raster =
      build_support_raster(room.s.V(), room.s.F(), floor_plane(), room.patch, kWindow, 200);
  EXPECT_TRUE(raster.down_hit({-0.6, 0.3}));
}

TEST(SupportRaster, AnEmptyPatchDecidesNothing) {
  const Room room;
  const SupportRaster raster =
      build_support_raster(room.s.V(), room.s.F(), floor_plane(), {}, kWindow);
  EXPECT_FALSE(raster.down_hit({0, 0}));
  EXPECT_EQ(raster.clean_cells(), 0);
}

}  // namespace
}  // namespace plinth
