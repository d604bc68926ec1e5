// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/click_sets.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/validation.h"

namespace plinth {
namespace {

TEST(ClickSets, ParsesGridsRandomSetsAndPointsAndNamesWhatIsWrong) {
  const ClickSet grid = parse_click_set("grid:0.05");
  EXPECT_EQ(grid.kind, ClickSet::Kind::kGrid);
  EXPECT_EQ(grid.spacing, 0.05);
  const ClickSet random = parse_click_set("random:12:7");
  EXPECT_EQ(random.kind, ClickSet::Kind::kRandom);
  EXPECT_EQ(random.count, 12);
  EXPECT_EQ(random.seed, 7u);
  EXPECT_EQ(parse_click_set("random:3").seed, 1u);
  const ClickSet points = parse_click_set("0,0,0.75;0.1,0.2,0.75");
  ASSERT_EQ(points.points.size(), 2u);
  EXPECT_EQ(points.points[1], Eigen::Vector3d(0.1, 0.2, 0.75));
  // the text round-trips
  EXPECT_EQ(click_set_text(parse_click_set(
                click_set_text(random).substr(0, click_set_text(random).find(' ')))),
            click_set_text(random));
  for (const char* bad :
       {"grid:x", "grid:0", "random:0", "random:2.5", "random:3:-1", "1,2", "grid", "1,2,nan"}) {
    EXPECT_THROW(parse_click_set(bad), std::invalid_argument) << bad;
  }
}

TEST(ClickSets, AGridClicksEveryShelfLevelAndNothingUnderABoard) {
  const auto shelf = load_placement_model("gen:shelf");
  ClickSet set = parse_click_set("grid:0.05");
  const std::vector<Eigen::Vector3d> clicks = clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 0);
  ASSERT_FALSE(clicks.empty());
  // every click is on the surface, on a face that faces up, with room above it
  std::set<long> levels;
  for (const Eigen::Vector3d& p : clicks) {
    const RayScene::Closest c = shelf->rays().closest_point(p, 1e-3);
    ASSERT_GE(c.face, 0);
    EXPECT_LT(c.distance, 1e-6);
    EXPECT_LT(shelf->rays().intersect(p + Eigen::Vector3d(0, 0, 1e-4), {0, 0, 1}, 0.01).face, 0)
        << p.transpose();
    levels.insert(std::lround(p.z() * 1000));
  }
  // more than one level: the shelf's boards and its top
  EXPECT_GE(levels.size(), 3u);
  // the same clicks again
  EXPECT_EQ(clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 0), clicks);
  // a random set: its count, on upward faces, seeded per environment
  set = parse_click_set("random:20:3");
  const auto a = clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 0);
  const auto b = clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 1);
  EXPECT_EQ(a.size(), 20u);
  EXPECT_NE(a, b);
}

TEST(ClickSets, RandomClicksHaveRoomAboveThem) {
  // a 1 m board on a 0.4 m block whose top touches the board's underside: the block's top faces
  // up but is covered; every random click has the room a grid click needs, and there are as
  // many as asked
  ScenePart board{"gen:box:x=1,y=1,z=0.02"}, block{"gen:box:x=0.4,y=0.4,z=0.7"};
  board.X_WP.translation() = Eigen::Vector3d(0, 0, 0.7);
  const auto scene = prepare_placement_model(load_scene({board, block}, "board on a block"));
  const ClickSet set = parse_click_set("random:400:5");
  const auto clicks = clicks_for(*scene, set, {0, 0, -1}, 0);
  ASSERT_EQ(clicks.size(), 400u);
  for (const Eigen::Vector3d& p : clicks) {
    EXPECT_NEAR(p.z(), 0.72, 1e-9) << p.transpose();
  }
  // the plain sampler (as plinth validate draws) lands on the covered top too
  const auto plain = sample_clicks(scene->model().mesh, 400, {0, 0, -1}, set.max_slope, set.seed);
  const auto covered = std::count_if(plain.begin(), plain.end(),
                                     [](const Eigen::Vector3d& p) { return p.z() < 0.71; });
  EXPECT_GT(covered, 20);
}

TEST(ClickSets, AGridRegionKeepsOnlyTheClicksInsideIt) {
  const auto shelf = load_placement_model("gen:shelf");
  ClickSet set = parse_click_set("grid:0.05");
  const auto all = clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 0);
  // a box around the lower half of the shelf, across and up
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3d& p : all) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double mid_x = 0.5 * (lo.x() + hi.x()), mid_z = 0.5 * (lo.z() + hi.z());
  set.region = Eigen::AlignedBox3d(Eigen::Vector3d(lo.x() - 1, lo.y() - 1, lo.z() - 1),
                                   Eigen::Vector3d(mid_x, hi.y() + 1, mid_z));
  const auto some = clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 0);
  ASSERT_FALSE(some.empty());
  EXPECT_LT(some.size(), all.size() / 2);
  for (const Eigen::Vector3d& p : some) {
    EXPECT_LE(p.x(), mid_x);
    EXPECT_LE(p.z(), mid_z);
  }
  // the region is part of the set's fingerprint
  EXPECT_NE(click_set_text(set), click_set_text(parse_click_set("grid:0.05")));
  // a region off the environment: no clicks
  set.region = Eigen::AlignedBox3d(Eigen::Vector3d(10, 10, 10), Eigen::Vector3d(11, 11, 11));
  EXPECT_TRUE(clicks_for(*shelf, set, Eigen::Vector3d(0, 0, -1), 0).empty());
}

TEST(ClickSets, JsonReadsBackEverySetting) {
  for (const char* text : {"grid:0.05", "random:7:42", "0.1,0.2,0.75;0.3,0.4,0.75"}) {
    ClickSet set = parse_click_set(text);
    set.max_slope = 0.25;
    set.region = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(1, 2, 3));
    const ClickSet back = click_set_from_json(click_set_json(set));
    EXPECT_EQ(click_set_text(back), click_set_text(set)) << text;
    EXPECT_EQ(back.points, set.points);
  }
  nlohmann::json bad = click_set_json(parse_click_set("grid:0.05"));
  bad["kind"] = "spiral";
  EXPECT_THROW(click_set_from_json(bad), std::invalid_argument);
  bad.erase("kind");
  EXPECT_THROW(click_set_from_json(bad), std::invalid_argument);
}

}  // namespace
}  // namespace plinth
