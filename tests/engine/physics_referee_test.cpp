// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/physics_referee.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "tests/engine/test_placement.h"

namespace plinth {
namespace {

using test::prepare;

TEST(PhysicsReferee, ConvexPiecesSplitConcavePartsAndAreCached) {
  // the table's top and legs come apart; the pieces are the same from the cache
  const Mesh table = load_model("gen:table").mesh;
  const std::filesystem::path dir = ::testing::TempDir() + "/plinth_referee_pieces";
  std::filesystem::remove_all(dir);
  const std::vector<MatX3d> fresh = convex_pieces(table, {}, dir);
  EXPECT_GE(fresh.size(), 5u);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  const std::vector<MatX3d> cached = convex_pieces(table, {}, dir);
  ASSERT_EQ(cached.size(), fresh.size());
  for (size_t k = 0; k < fresh.size(); ++k) {
    EXPECT_EQ(cached[k], fresh[k]);
  }
  // a finer concavity is another entry
  ConvexDecompositionOptions fine;
  fine.concavity = 0.001;
  convex_pieces(table, fine, dir);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 2);
  std::filesystem::remove_all(dir);
}

// an open sheet (one board face, a MORSE part's top) holds a cube: its piece gets a back
TEST(PhysicsReferee, AFlatSheetHoldsAnObject) {
  Mesh sheet;
  sheet.V.resize(4, 3);
  sheet.V << -0.5, -0.5, 0, 0.5, -0.5, 0, 0.5, 0.5, 0, -0.5, 0.5, 0;
  sheet.F.resize(2, 3);
  sheet.F << 0, 1, 2, 0, 2, 3;
  const std::vector<MatX3d> pieces = convex_pieces(sheet);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_NEAR(pieces[0].col(2).minCoeff(), -0.001, 1e-12);  // behind the up-facing faces
  const auto cube = prepare("gen:cube");
  Placement p;
  p.X_WO.translation() = Eigen::Vector3d(0, 0, -cube->model().mesh.V.col(2).minCoeff());
  const RefereeVerdict v =
      referee(convex_pieces(cube->model().mesh), cube->model().centroid(), pieces, p);
  EXPECT_TRUE(v.judged);
  EXPECT_TRUE(v.stays) << v.moved;
}

// drop every placement plinth reports at the click; returns (stayed, reported)
std::pair<int, int> drop_all(const std::vector<std::string>& objects, const std::string& env_spec,
                             const Eigen::Vector3d& click, std::vector<std::string>* failures) {
  const auto env = prepare(env_spec);
  const std::vector<MatX3d> env_pieces = convex_pieces(env->model().mesh);
  const RayScene::Closest at = env->rays().closest_point(click, 0.05);
  EXPECT_GE(at.face, 0) << env_spec;
  int reported = 0, stayed = 0;
  for (const std::string& o : objects) {
    const auto object = prepare(o);
    const std::vector<MatX3d> object_pieces = convex_pieces(object->model().mesh);
    PlacementOptions options;
    options.all = true;
    options.clearance = false;
    const PlacementResult r = place(*object, *env, at.p, options);
    EXPECT_FALSE(r.placements.empty()) << o << " on " << env_spec;
    for (const Placement& p : r.placements) {
      if (!p.at_click) {
        continue;  // the ECoG poses repeat the click's on these uniform supports
      }
      const RefereeVerdict v = referee(object_pieces, object->model().centroid(), env_pieces, p);
      ++reported;
      stayed += v.stays ? 1 : 0;
      if (!v.stays && failures) {
        failures->push_back(o + " cluster " + std::to_string(p.object_cluster) + " yaw " +
                            std::to_string(p.yaw) + ": moved " + std::to_string(v.moved) +
                            " m, turned " + std::to_string(v.turned) + " rad");
      }
    }
  }
  return {stayed, reported};
}

// box-like objects on a flat convex slab: every reported placement stays in physics
TEST(PhysicsReferee, EveryReportedRestOfABoxLikeObjectOnASlabStays) {
  std::vector<std::string> failures;
  const auto [stayed, reported] =
      drop_all({"gen:cube", "gen:box", "gen:l_shape", "gen:four_legged"}, "gen:box:x=1,y=1,z=0.05",
               {0.1, -0.05, 0.05}, &failures);
  EXPECT_GT(reported, 30);
  EXPECT_EQ(stayed, reported) << ::testing::PrintToString(failures);
}

// a faceted cylinder and a 15 degree slope: measured 147 of 147 since rests settle on the
// object's lowest points and need an 8 degree tipping angle (before: 225 of 237, the cylinder
// rolling off strips of its side and the four-legged figure off its back on the slope)
TEST(PhysicsReferee, PrecisionOnAFacetedCylinderAndASlope) {
  const double a = 15 * M_PI / 180;
  std::vector<std::string> failures;
  const auto flat = drop_all({"gen:cylinder:segments=24"}, "gen:box:x=1,y=1,z=0.05",
                             {0.1, -0.05, 0.05}, &failures);
  const auto slope = drop_all(
      {"gen:cube", "gen:box", "gen:l_shape", "gen:four_legged", "gen:cylinder:segments=24"},
      "gen:tilted_plane", {0.0, -0.05 * std::cos(a), 0.25 * std::sin(a)}, &failures);
  const int stayed = flat.first + slope.first, reported = flat.second + slope.second;
  EXPECT_GT(reported, 100);
  EXPECT_GE(double(stayed), 0.99 * reported) << ::testing::PrintToString(failures);
  std::printf("referee: %d of %d placements stay (%.1f%%)\n", stayed, reported,
              100.0 * stayed / reported);
}

TEST(PhysicsReferee, APoseThePlannerWouldRejectFalls) {
  // the L-shape on its foot's end: its CoG is beyond the 3 cm end face
  const auto l = prepare("gen:l_shape");
  const auto slab = prepare("gen:box:x=1,y=1,z=0.05");
  Placement p;
  p.X_WO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  p.X_WO.translation() = Eigen::Vector3d(0, 0, 0.05 + 0.2);
  const RefereeVerdict v = referee(convex_pieces(l->model().mesh), l->model().centroid(),
                                   convex_pieces(slab->model().mesh), p);
  EXPECT_FALSE(v.stays);
  EXPECT_GT(v.turned, 0.5);
}

}  // namespace
}  // namespace plinth
