// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/placement.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "datasets/generated/box_union.h"
#include "engine/datasets_path.h"
#include "engine/error.h"
#include "tests/engine/drop_probability.h"
#include "tests/engine/test_placement.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

using test::prepare;

// the environment cluster hit straight down from above p
int32_t cluster_below(const PlacementModel& env, const Eigen::Vector3d& p) {
  const RayScene::Hit hit =
      env.rays().intersect(p + Eigen::Vector3d(0, 0, 0.05), -Eigen::Vector3d::UnitZ());
  return hit.face < 0 ? -1 : env.clusters().face_cluster[size_t(hit.face)];
}

// the object's lowest point in W at a placement
double lowest_z(const PlacementModel& object, const Placement& p) {
  double z = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < object.model().mesh.V.rows(); ++v) {
    z = std::min(z, (p.X_WO * object.model().mesh.V.row(v).transpose()).z());
  }
  return z;
}

// the cluster or hull facet a placement rests on
const Cluster& contact_of(const PlacementModel& object, const Placement& p) {
  return p.hull_facet >= 0 ? object.hull_facets()[size_t(p.hull_facet)]
                           : object.clusters().clusters[size_t(p.object_cluster)];
}

// the object's CoG in W at a placement
Eigen::Vector3d cog_W(const PlacementModel& object, const Placement& p) {
  return p.X_WO * object.model().centroid();
}

TEST(Placement, CubeOnATableRestsOnEachFaceAtFourYawsAtTheClick) {
  const auto cube = prepare("gen:cube");
  const auto table = prepare("gen:table");
  const Eigen::Vector3d click(0.1, 0.05, 0.75);
  PlacementOptions options;
  options.all = true;
  const PlacementResult r = place(*cube, *table, click, options);
  ASSERT_EQ(r.object_clusters.size(), 6u);
  // at the click: 6 faces x 4 yaws, all resting, touching the table top, the CoG over the click
  std::set<std::pair<int32_t, int>> at_click;
  for (const Placement& p : r.placements) {
    EXPECT_EQ(p.kind, PlacementKind::kRest);
    EXPECT_NEAR(lowest_z(*cube, p), 0.75, 1e-6);
    EXPECT_NEAR(p.margin, 0.05, 1e-3);  // half the side
    EXPECT_GT(p.clearance, 0.0);
    if (p.at_click) {
      at_click.insert({p.object_cluster, int(std::lround(p.yaw / (std::numbers::pi / 2)))});
      const Eigen::Vector3d c = cog_W(*cube, p);
      EXPECT_NEAR(c.x(), 0.1, 1e-6);
      EXPECT_NEAR(c.y(), 0.05, 1e-6);
      EXPECT_NEAR(c.z(), 0.8, 1e-6);
    }
  }
  EXPECT_EQ(at_click.size(), 24u);
  // the ECoG poses too (the table top's CoG is its centre): 48 in all, click ones first
  EXPECT_EQ(r.placements.size(), 48u);
  EXPECT_TRUE(r.placements.front().at_click);
  EXPECT_FALSE(r.placements.back().at_click);
  EXPECT_EQ(r.candidates, 48);
  // the first feasible one alone, without `all`
  const PlacementResult first = place(*cube, *table, click);
  ASSERT_EQ(first.placements.size(), 1u);
  EXPECT_TRUE(first.placements[0].at_click);
  EXPECT_EQ(first.evaluated, 1);
}

TEST(Placement, ClickOnlyTriesOnlyThePosesAtTheClick) {
  const auto cube = prepare("gen:cube");
  const auto table = prepare("gen:table");
  PlacementOptions options;
  options.all = true;
  options.click_only = true;
  // the 24 poses at the click, none at the table top's centre
  const PlacementResult r = place(*cube, *table, {0.1, 0.05, 0.75}, options);
  EXPECT_EQ(r.candidates, 24);
  ASSERT_EQ(r.placements.size(), 24u);
  for (const Placement& p : r.placements) {
    EXPECT_TRUE(p.at_click);
  }
  // a click whose own poses all hang off the edge finds nothing, though the centre would hold
  const Eigen::Vector3d over_edge(0.5995, 0.0, 0.75);  // CoG 0.5 mm inside the top's edge
  const PlacementResult off = place(*cube, *table, over_edge, options);
  EXPECT_TRUE(off.placements.empty());
  EXPECT_EQ(off.rejected[size_t(PlacementTest::kStability)], 24);
  options.click_only = false;
  EXPECT_EQ(place(*cube, *table, over_edge, options).placements.size(), 24u);
}

TEST(Placement, AQueryPastItsTimeLimitThrowsSayingHowFarItGot) {
  const auto mug = prepare("gen:mug");
  const auto shelf = prepare("gen:shelf");
  PlacementOptions options;
  for (const bool all : {false, true}) {
    options.all = all;
    options.time_limit_s = 1e-9;
    try {
      place(*mug, *shelf, {0.1, 0.15, 0.42}, options);
      FAIL() << "no timeout";
    } catch (const QueryTimeout& e) {
      EXPECT_NE(std::string(e.what()).find("timed out"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("candidates"), std::string::npos) << e.what();
    }
    // a limit it keeps within changes nothing
    options.time_limit_s = 60;
    PlacementOptions unlimited = options;
    unlimited.time_limit_s = 0;
    EXPECT_EQ(place(*mug, *shelf, {0.1, 0.15, 0.42}, options).placements.size(),
              place(*mug, *shelf, {0.1, 0.15, 0.42}, unlimited).placements.size());
  }
}

TEST(Placement, BoxOverAHoleLargerThanItsFootHasNothingUnderIt) {
  const auto box = prepare("gen:box:x=0.06,y=0.06,z=0.04");
  const auto plate = prepare("gen:plate_with_hole");  // hole 0.1 at the centre
  PlacementOptions options;
  options.all = true;
  // a click on the plate beside the hole: the ECoG (the hole's centre) poses all fail
  const PlacementResult r = place(*box, *plate, {0.1, 0.0, 0.02}, options);
  EXPECT_GT(r.rejected[size_t(PlacementTest::kStability)], 0);
  for (const Placement& p : r.placements) {
    EXPECT_TRUE(p.at_click);
    EXPECT_GT(std::abs(cog_W(*box, p).x()), 0.05 + 0.03 - 1e-6);  // the foot is on the plate
  }
  // the box centred over the hole: clicks there are off the plate's surface
  EXPECT_THROW(place(*box, *plate, {0.0, 0.0, 0.02}, options), InputError);
}

TEST(Placement, BoxOnALedgeNarrowerThanItsFootFailsInclusion) {
  // every face of the box is wider than the ledge both ways
  const auto box = prepare("gen:box:x=0.2,y=0.1,z=0.08");
  const auto wall = prepare("gen:wall_ledge");  // ledge 0.05 deep, top at z = 0.3
  const Eigen::Vector3d click(0.0, -0.025, 0.3);
  const int32_t ledge = cluster_below(*wall, click);
  ASSERT_GE(ledge, 0);
  EXPECT_EQ(wall->clusters().clusters[size_t(ledge)].convexity, Convexity::kNotClassified);
  PlacementOptions options;
  options.all = true;
  const PlacementResult r = place(*box, *wall, click, options);
  EXPECT_TRUE(r.placements.empty());
  EXPECT_GT(r.rejected[size_t(PlacementTest::kInclusion)], 0);
  EXPECT_FALSE(r.note.empty());
  // a box that fits on the ledge stays
  const auto small = prepare("gen:box:x=0.1,y=0.04,z=0.05");
  const PlacementResult fits = place(*small, *wall, click, options);
  ASSERT_FALSE(fits.placements.empty());
  for (const Placement& p : fits.placements) {
    EXPECT_NEAR(lowest_z(*small, p), 0.3, 1e-6);
  }
}

TEST(Placement, BoxAcrossANarrowBeamIsStableOverItUnlessFullSupportIsDemanded) {
  const auto box = prepare("gen:box:x=0.2,y=0.1,z=0.05");
  const auto beam = prepare("gen:bar_on_posts");  // bar 0.02 wide along x, top at z = 0.3
  const Eigen::Vector3d click(0.1, 0.0, 0.3);
  PlacementOptions options;
  options.all = true;
  const PlacementResult r = place(*box, *beam, click, options);
  ASSERT_FALSE(r.placements.empty());
  for (const Placement& p : r.placements) {
    // CV-CV: no inclusion test; the CoG is over the beam
    const Eigen::Vector3d c = cog_W(*box, p);
    EXPECT_LE(std::abs(c.y()), 0.01 + 1e-9);
    EXPECT_NEAR(lowest_z(*box, p), 0.3, 1e-6);
  }
  options.full_support = true;
  const PlacementResult full = place(*box, *beam, click, options);
  EXPECT_TRUE(full.placements.empty());
  EXPECT_GT(full.rejected[size_t(PlacementTest::kInclusion)], 0);
}

TEST(Placement, LShapeIsStableOnlyWithItsCoGOverItsFoot) {
  const auto l = prepare("gen:l_shape");
  const auto table = prepare("gen:table");
  PlacementOptions options;
  options.all = true;
  const PlacementResult r = place(*l, *table, {0.0, 0.0, 0.75}, options);
  ASSERT_FALSE(r.placements.empty());
  EXPECT_GT(r.rejected[size_t(PlacementTest::kStability)], 0);
  for (const Placement& p : r.placements) {
    EXPECT_GE(p.margin, 0.0);
    // the CoG is over the support hull, which lies on the table top
    const Eigen::Vector3d c = cog_W(*l, p);
    EXPECT_GT(c.z(), 0.75);
  }
  // it rests on its bottom, its back and its two L-shaped sides; never on the upright's top or
  // the foot's end (the CoG is outside both), nor on the inner faces (CONCAVE on a CONVEX top
  // that does not fit inside them)
  std::set<std::array<long, 3>> normals;
  int diagonal = 0;
  for (const Placement& p : r.placements) {
    if (p.hull_facet >= 0) {
      // beyond the paper: the hull facet from the foot's tip to the upright's top
      const Eigen::Vector3d n = l->hull_facets()[size_t(p.hull_facet)].n_M;
      EXPECT_GT(n.x(), 0.3);
      EXPECT_GT(n.z(), 0.3);
      ++diagonal;
      continue;
    }
    const Eigen::Vector3d n = contact_of(*l, p).n_M;
    normals.insert({std::lround(n.x()), std::lround(n.y()), std::lround(n.z())});
  }
  const std::set<std::array<long, 3>> expected = {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  EXPECT_EQ(normals, expected);
  EXPECT_GT(diagonal, 0);
}

TEST(Placement, BoxOnATiltedPlaneIsStableWithItsCoGOverTheSupport) {
  const auto box = prepare("gen:box:x=0.1,y=0.1,z=0.05");
  const auto slope = prepare("gen:tilted_plane");  // 15 degrees about x
  const double a = 15 * std::numbers::pi / 180;
  // the top's centre
  const Eigen::Vector3d top_n(0, -std::sin(a), std::cos(a));
  const Eigen::Vector3d click = Eigen::Vector3d(0, 0, 0.2 * std::sin(a) + 0.01 * std::cos(a));
  const PlacementModel& env = *slope;
  const RayScene::Closest at = env.rays().closest_point(click, 0.1);
  ASSERT_GE(at.face, 0);
  PlacementOptions options;
  options.all = true;
  const PlacementResult r = place(*box, *slope, at.p, options);
  ASSERT_FALSE(r.placements.empty());
  for (const Placement& p : r.placements) {
    EXPECT_EQ(p.kind, PlacementKind::kRest);
    EXPECT_GE(p.margin, 0.0);
    // the box's face lies on the tilted top: its CoG sits 0.025 or 0.05 above it along the normal
    const double height = (cog_W(*box, p) - at.p).dot(top_n);
    EXPECT_TRUE(std::abs(height - 0.025) < 1e-6 || std::abs(height - 0.05) < 1e-6) << height;
  }
  // too steep for the friction: nothing holds
  options.friction = 0.2;
  const PlacementResult slippery = place(*box, *slope, at.p, options);
  EXPECT_TRUE(slippery.placements.empty());
}

TEST(Placement, FourLeggedFigureStandsOnItsTableLegCluster) {
  const auto dog = prepare("gen:four_legged");
  const auto table = prepare("gen:table");
  PlacementOptions options;
  options.all = true;
  const PlacementResult r = place(*dog, *table, {0.0, 0.0, 0.75}, options);
  ASSERT_FALSE(r.placements.empty());
  bool on_legs = false;
  for (const Placement& p : r.placements) {
    const Cluster& k = contact_of(*dog, p);
    if (k.table_leg && k.parts == 4) {
      on_legs = true;
      EXPECT_NEAR(lowest_z(*dog, p), 0.75, 1e-6);
      EXPECT_GT(p.margin, 0.0);
    }
  }
  EXPECT_TRUE(on_legs);
}

TEST(Placement, AClickOnAMiddleShelfLevelPlacesOnThatLevel) {
  const auto box = prepare("gen:box:x=0.1,y=0.1,z=0.1");
  const auto shelf = prepare("gen:shelf");  // boards at z = 0, 0.393, 0.787, 1.18 (top 0.02)
  const double level = (1.2 - 0.02) / 3 + 0.02;
  const PlacementResult r = place(*box, *shelf, {0.0, 0.0, level});
  ASSERT_EQ(r.placements.size(), 1u);
  EXPECT_NEAR(lowest_z(*box, r.placements[0]), level, 1e-6);
  EXPECT_EQ(r.placements[0].env_cluster, r.click_cluster);
}

TEST(Placement, MugHangsByItsHandleOnABar) {
  // a roomy handle (inner radius 25 mm) and a 10 mm bar
  const auto mug = prepare("gen:mug:handle_low=0.02,handle_high=0.09");
  const auto bar = prepare("gen:bar_on_posts:bar=0.01,post=0.01");
  PlacementOptions options;
  options.all = true;
  const Eigen::Vector3d click(0.05, 0.0, 0.3);
  const PlacementResult r = place(*mug, *bar, click, options);
  std::vector<Placement> hangs;
  for (const Placement& p : r.placements) {
    if (p.kind == PlacementKind::kHang) {
      hangs.push_back(p);
    }
  }
  ASSERT_FALSE(hangs.empty()) << r.note;
  bool upright = false;
  for (const Placement& p : hangs) {
    EXPECT_LT(cog_W(*mug, p).z(), 0.3);  // the CoG below the bar's top
    // by the handle's inner surface, facing into its opening (centred at x = 0.04, z = 0.055)
    const Cluster& k = contact_of(*mug, p);
    EXPECT_GT(k.p_MC.x(), 0.04);
    EXPECT_GT((Eigen::Vector3d(0.04, 0, 0.055) - k.p_MC).dot(k.n_M), 0.0);
    EXPECT_NE(k.convexity, Convexity::kConvex);
    // the handle's plane across the bar (along x): the mug turned a quarter
    EXPECT_NEAR(std::abs(std::sin(p.yaw)), 1.0, 1e-9);
    upright = upright || k.n_M.z() < -0.9;
  }
  EXPECT_TRUE(upright);  // one hangs nearly upright, by the top of the opening
  // the handle's inner cluster given by a point alone: still hangs
  const Cluster& inner = contact_of(*mug, hangs[0]);
  options.contact_points_O = {inner.p_MC};
  const PlacementResult given = place(*mug, *bar, click, options);
  ASSERT_EQ(given.object_clusters.size(), 1u);
  EXPECT_FALSE(given.placements.empty());
}

TEST(Placement, ClearErrorsForAClickOffTheSurfaceAndAContactOffTheObject) {
  const auto cube = prepare("gen:cube");
  const auto table = prepare("gen:table");
  try {
    place(*cube, *table, {5, 5, 5});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gen:table");
    EXPECT_NE(e.problem().find("click"), std::string::npos);
  }
  PlacementOptions options;
  options.contact_points_O = {Eigen::Vector3d(1, 1, 1)};
  try {
    place(*cube, *table, {0, 0, 0.75}, options);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gen:cube");
    EXPECT_NE(e.problem().find("contact point"), std::string::npos);
  }
  options.contact_points_O.clear();
  options.yaw_steps = 0;
  EXPECT_THROW(place(*cube, *table, {0, 0, 0.75}, options), std::invalid_argument);
}

// an OFF file of boxes, each its own closed component; `inward` ones wound inward (cavities)
std::string boxes_off(const std::vector<std::pair<gen::Box, bool>>& boxes) {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3i> faces;
  for (const auto& [b, inward] : boxes) {
    MatX3d V;
    MatX3i F;
    gen::box_union({b}, V, F);
    const int32_t base = int32_t(points.size());
    for (Eigen::Index v = 0; v < V.rows(); ++v) {
      points.push_back(V.row(v).transpose());
    }
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3i t = F.row(f).transpose().array() + base;
      faces.push_back(inward ? Eigen::Vector3i(t.x(), t.z(), t.y()) : t);
    }
  }
  std::ostringstream off;
  off << "OFF\n" << points.size() << " " << faces.size() << " 0\n";
  for (const Eigen::Vector3d& p : points) {
    off << p.x() << " " << p.y() << " " << p.z() << "\n";
  }
  for (const Eigen::Vector3i& t : faces) {
    off << "3 " << t.x() << " " << t.y() << " " << t.z() << "\n";
  }
  return off.str();
}

TEST(Placement, AnObjectWhollyInsideASolidIsRejectedAndOneInACavityIsNot) {
  const auto cube = prepare("gen:cube:side=0.04");
  // a block with a plate sealed inside it: a cube on the plate touches no surface of the block
  const std::string buried = test::write_file(
      "buried.off",
      boxes_off({{{Eigen::Vector3d(-0.2, -0.2, 0), Eigen::Vector3d(0.2, 0.2, 0.4)}, false},
                 {{Eigen::Vector3d(-0.1, -0.1, 0.1), Eigen::Vector3d(0.1, 0.1, 0.12)}, false}}));
  const auto block = prepare(buried);
  EXPECT_TRUE(block->inside_solid({0, 0, 0.2}));
  EXPECT_FALSE(block->inside_solid({0, 0, 0.5}));
  const PlacementResult r = place(*cube, *block, {0, 0, 0.12});
  EXPECT_TRUE(r.placements.empty());
  EXPECT_GT(r.rejected[size_t(PlacementTest::kCollision)], 0);
  // a hollow block (an inward-wound inner shell): the cube on the cavity's floor is outside
  const std::string hollow = test::write_file(
      "hollow.off",
      boxes_off(
          {{{Eigen::Vector3d(-0.2, -0.2, 0), Eigen::Vector3d(0.2, 0.2, 0.4)}, false},
           {{Eigen::Vector3d(-0.15, -0.15, 0.05), Eigen::Vector3d(0.15, 0.15, 0.35)}, true}}));
  const auto shell = prepare(hollow);
  EXPECT_FALSE(shell->inside_solid({0, 0, 0.2}));
  EXPECT_TRUE(shell->inside_solid({0, 0, 0.02}));
  const PlacementResult in_cavity = place(*cube, *shell, {0, 0, 0.05});
  ASSERT_EQ(in_cavity.placements.size(), 1u) << in_cavity.note;
  EXPECT_NEAR(lowest_z(*cube, in_cavity.placements[0]), 0.05, 1e-6);
}

// beyond the paper: a mug lies on its side on the hull facet through its body and its handle
void expect_rests_on_body_and_handle(const PlacementModel& mug, const PlacementModel& table,
                                     const Eigen::Vector3d& click, double handle_x) {
  PlacementOptions options;
  options.all = true;
  options.clearance = false;
  options.min_margin = 0;  // the YCB mug leans on its handle with its CoG 0.5 mm inside
  options.min_tip_angle = 0;
  const PlacementResult r = place(mug, table, click, options);
  bool side = false;
  for (const Placement& p : r.placements) {
    if (p.hull_facet < 0) {
      continue;
    }
    const Cluster& f = mug.hull_facets()[size_t(p.hull_facet)];
    // the facet's corners: some on the handle, some on the body (its rim and base beside it)
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::Vector2d& c : f.hull) {
      const double x = (f.p_MC + c.x() * f.u_M + c.y() * f.w_M).x();
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (std::abs(f.n_M.z()) < 0.3 && hi > handle_x && lo < handle_x - 0.015) {
      side = true;
      EXPECT_GE(p.margin, 0.0);
      EXPECT_NEAR(lowest_z(mug, p), click.z(), 1e-6);
    }
  }
  EXPECT_TRUE(side) << mug.model().source << ": " << mug.hull_facets().size() << " facets";
}

TEST(PlacementRealData, TheYcbMugOnItsSideRestsOnAHullFacetThroughBodyAndHandle) {
  // (the generated mug's handle is too small to lean on: its CoG rolls it back onto the body)
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets not found";
  }
  const auto table = prepare("gen:table");
  expect_rests_on_body_and_handle(*prepare((*root / "ycb/025_mug.ply").string()), *table,
                                  {0.0, 0.0, 0.75}, 0.04);
}

// every resting pose the quasi-static drop reference (trimesh's compute_stable_poses method,
// tests/engine/drop_probability.h) gives 5% or more, plinth finds on a flat table, for every
// YCB object: its placements' downward directions include the facet's normal within 5 degrees
TEST(PlacementRealData, EveryYcbRestingPoseOfFivePercentOrMoreIsFound) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets not found";
  }
  const auto slab = prepare("gen:box:x=1,y=1,z=0.05");
  int poses = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*root / "ycb")) {
    if (entry.path().extension() != ".ply") {
      continue;
    }
    const auto object = prepare(entry.path().string());
    PlacementOptions options;
    options.all = true;
    options.clearance = false;
    options.yaw_steps = 1;
    // the quasi-static reference counts a bottle on the strip its side's hull gives; plinth
    // rejects such rests by default (a nudge rolls them: the 8 degree tipping angle), and finds
    // them when asked
    options.min_margin = 0;
    options.min_tip_angle = 0;
    const PlacementResult r = place(*object, *slab, {0.0, 0.0, 0.05}, options);
    for (const test::DropPose& d :
         test::drop_poses(object->model().mesh.V, object->model().centroid())) {
      if (d.probability < 0.05) {
        break;
      }
      ++poses;
      double best = M_PI;
      for (const Placement& p : r.placements) {
        const Eigen::Vector3d down_O = p.X_WO.linear().transpose() * Eigen::Vector3d(0, 0, -1);
        best = std::min(best, std::acos(std::clamp(down_O.dot(d.n_O), -1.0, 1.0)));
      }
      EXPECT_LT(best, 5 * M_PI / 180)
          << entry.path().filename().string() << ": the pose on " << d.n_O.transpose()
          << " (probability " << d.probability << ") is " << best * 180 / M_PI
          << " degrees from plinth's nearest";
    }
  }
  EXPECT_GE(poses, 40);  // 20 objects, most with two or more likely poses
}

TEST(Placement, AllCandidatesGiveTheSameAnswerOnOneOrTwoThreads) {
  const auto mug = prepare("gen:mug:handle_low=0.02,handle_high=0.09");
  const auto bar = prepare("gen:bar_on_posts:bar=0.01,post=0.01");
  PlacementOptions options;
  options.all = true;
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    return place(*mug, *bar, {0.05, 0.0, 0.3}, options);
  };
  const PlacementResult one = run(1), two = run(2);
  ASSERT_EQ(one.placements.size(), two.placements.size());
  EXPECT_EQ(one.rejected, two.rejected);
  EXPECT_EQ(one.rays, two.rays);
  for (size_t k = 0; k < one.placements.size(); ++k) {
    EXPECT_EQ(one.placements[k].object_cluster, two.placements[k].object_cluster);
    EXPECT_EQ(one.placements[k].yaw, two.placements[k].yaw);
    EXPECT_TRUE(one.placements[k].X_WO.isApprox(two.placements[k].X_WO, 0.0));
    EXPECT_EQ(one.placements[k].clearance, two.placements[k].clearance);
  }
}

// every candidate tested (no clearance) with and without one of the search's shortcuts (a
// switch of PlacementOptions): both answers, the same placements in both
std::pair<PlacementResult, PlacementResult> with_and_without(const PlacementModel& object,
                                                             const PlacementModel& env,
                                                             const Eigen::Vector3d& p_WClick,
                                                             bool PlacementOptions::*shortcut) {
  PlacementOptions with, without;
  with.all = without.all = true;
  with.clearance = without.clearance = false;
  without.*shortcut = false;
  PlacementResult a = place(object, env, p_WClick, with);
  PlacementResult b = place(object, env, p_WClick, without);
  const std::string what = object.model().source + " on " + env.model().source;
  EXPECT_EQ(a.candidates, b.candidates) << what;
  EXPECT_EQ(a.placements.size(), b.placements.size()) << what;
  for (size_t k = 0; k < std::min(a.placements.size(), b.placements.size()); ++k) {
    EXPECT_EQ(a.placements[k].object_cluster, b.placements[k].object_cluster) << what;
    EXPECT_EQ(a.placements[k].hull_facet, b.placements[k].hull_facet) << what;
    EXPECT_TRUE(a.placements[k].X_WO.isApprox(b.placements[k].X_WO, 0.0)) << what;
    EXPECT_EQ(a.placements[k].margin, b.placements[k].margin) << what;
  }
  EXPECT_LE(a.rays, b.rays) << what;
  return {std::move(a), std::move(b)};
}

// ... the stability bound: what it rejects, a later test would have (by stability, or earlier
// by inclusion)
void expect_bound_changes_no_answer(const PlacementModel& object, const PlacementModel& env,
                                    const Eigen::Vector3d& p_WClick) {
  const auto [a, b] = with_and_without(object, env, p_WClick, &PlacementOptions::stability_bound);
  const size_t stability = size_t(PlacementTest::kStability),
               inclusion = size_t(PlacementTest::kInclusion);
  EXPECT_EQ(a.rejected[stability] + a.rejected[inclusion],
            b.rejected[stability] + b.rejected[inclusion])
      << object.model().source << " on " << env.model().source;
}

TEST(Placement, TheStabilityBoundChangesNoAnswer) {
  const auto table = prepare("gen:table");
  const auto bar = prepare("gen:bar_on_posts:bar=0.01,post=0.01");
  const auto shelf = prepare("gen:shelf");
  const auto l_shape = prepare("gen:l_shape");
  const auto mug = prepare("gen:mug:handle_low=0.02,handle_high=0.09");
  const auto figure = prepare("gen:four_legged");
  expect_bound_changes_no_answer(*l_shape, *table, {0.0, 0.0, 0.75});
  expect_bound_changes_no_answer(*figure, *table, {0.1, 0.05, 0.75});
  expect_bound_changes_no_answer(*mug, *bar, {0.05, 0.0, 0.3});
  expect_bound_changes_no_answer(*mug, *table, {0.2, 0.1, 0.75});
  const Eigen::Vector3d p_WShelf = shelf->bounds().center();
  expect_bound_changes_no_answer(*mug, *shelf, {p_WShelf.x(), p_WShelf.y(), 0.0});
  // two boards 1 mm apart, the left one tilted down by 2 degrees from its right edge (its own
  // cluster, but its faces near that edge count as the right board's: within the coplanar slab
  // and angle): a block aimed half a millimetre inside the right board's edge rests on both,
  // which the environment's part of the bound must allow for
  ScenePart left{"gen:box:x=0.3,y=0.3,z=0.02"}, right{"gen:box:x=0.3,y=0.3,z=0.02"};
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(-2.0 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  left.X_WP.linear() = tilt;
  left.X_WP.translation() = Eigen::Vector3d(0, 0, 0.02) - tilt * Eigen::Vector3d(0.15, 0, 0.02);
  right.X_WP.translation() = Eigen::Vector3d(0.151, 0, 0);
  const auto boards = prepare_placement_model(load_scene({left, right}, "two boards"));
  const auto block = prepare("gen:box:x=0.1,y=0.1,z=0.05");
  const auto [a, b] =
      with_and_without(*block, *boards, {0.0015, 0, 0.02}, &PlacementOptions::stability_bound);
  EXPECT_TRUE(std::any_of(a.placements.begin(), a.placements.end(),
                          [](const Placement& p) { return p.at_click; }));
  // and aimed a tenth of a millimetre inside the far edge: the candidates at the click fall
  // before any ray (the environment hull leaves no margin there)
  const auto [c, d] =
      with_and_without(*block, *boards, {0.3009, 0, 0.02}, &PlacementOptions::stability_bound);
  EXPECT_LT(c.rays, d.rays);
}

// ... the held-off bound: the same rejection counts too (it decides early what judge_support
// would); the rays it spared
int64_t expect_held_off_changes_no_answer(const PlacementModel& object, const PlacementModel& env,
                                          const Eigen::Vector3d& p_WClick) {
  const auto [a, b] = with_and_without(object, env, p_WClick, &PlacementOptions::held_off_bound);
  EXPECT_EQ(a.rejected, b.rejected) << object.model().source << " on " << env.model().source;
  EXPECT_EQ(a.evaluated, b.evaluated);
  return b.rays - a.rays;
}

TEST(Placement, TheHeldOffBoundChangesNoAnswer) {
  const auto table = prepare("gen:table");
  const auto shelf = prepare("gen:shelf");
  const auto l_shape = prepare("gen:l_shape");
  const auto mug = prepare("gen:mug:handle_low=0.02,handle_high=0.09");
  const auto figure = prepare("gen:four_legged");
  // a 10 cm board on a block 11 mm tall: the block holds the board's CONVEX underside off a
  // support by more than any touching sample could overlap, yet within the rays' window
  ScenePart board{"gen:box:x=0.1,y=0.1,z=0.01"}, block{"gen:box:x=0.02,y=0.02,z=0.011"};
  board.X_WP.translation() = Eigen::Vector3d(0, 0, 0.011);
  const auto on_a_block = prepare_placement_model(load_scene({board, block}, "board on a block"));
  // and one that does touch, overlapping by 7.5 mm: a plate on a 3 mm pad (its own cluster, but
  // coplanar with the plate's underside) on a 4.5 mm strip across a board (coplanar with the
  // board's top), the pad over the strip when the plate aims at the board's middle: the bound
  // must allow for both slabs
  ScenePart plate{"gen:box:x=0.1,y=0.1,z=0.01"}, pad{"gen:box:x=0.06,y=0.06,z=0.003"};
  plate.X_WP.translation() = Eigen::Vector3d(0, 0, 0.003);
  const auto on_a_pad = prepare_placement_model(load_scene({plate, pad}, "plate on a pad"));
  ScenePart floor{"gen:box:x=1,y=1,z=0.02"}, strip{"gen:box:x=0.06,y=1,z=0.0045"};
  strip.X_WP.translation() = Eigen::Vector3d(0, 0, 0.02);
  const auto striped = prepare_placement_model(load_scene({floor, strip}, "board with a strip"));
  const Eigen::Vector3d p_WShelf = shelf->bounds().center();
  int64_t spared = 0;
  spared += expect_held_off_changes_no_answer(*on_a_block, *table, {0.1, 0.05, 0.75});
  spared += expect_held_off_changes_no_answer(*on_a_pad, *striped, {0.3, 0.3, 0.02});
  spared += expect_held_off_changes_no_answer(*l_shape, *table, {0.0, 0.0, 0.75});
  spared += expect_held_off_changes_no_answer(*figure, *table, {0.1, 0.05, 0.75});
  spared += expect_held_off_changes_no_answer(*mug, *table, {0.2, 0.1, 0.75});
  spared += expect_held_off_changes_no_answer(*figure, *shelf, {p_WShelf.x(), p_WShelf.y(), 0.0});
  // (some candidate was held off: the bound was put to the test)
  EXPECT_GT(spared, 0);
}

// queries at many clicks of a shelf level sharing a memo: each the answer of the query alone,
// the later ones casting fewer rays
TEST(Placement, AMemoAcrossClicksChangesNoAnswer) {
  const auto shelf = prepare("gen:shelf");
  const auto mug = prepare("gen:mug:handle_low=0.02,handle_high=0.09");
  for (const bool all : {false, true}) {
    PlacementOptions options;
    options.all = all;
    options.clearance = false;
    PlacementMemo memo;
    const Eigen::Vector3d c = shelf->bounds().center();
    int64_t rays_alone = 0, rays_memo = 0;
    for (const double dx : {-0.2, -0.1, 0.0, 0.1, 0.2}) {
      const Eigen::Vector3d p_WClick(c.x() + dx, c.y(), (1.2 - 0.02) / 3 + 0.02);
      const PlacementResult alone = place(*mug, *shelf, p_WClick, options);
      const PlacementResult with = place(*mug, *shelf, p_WClick, options, &memo);
      ASSERT_EQ(alone.placements.size(), with.placements.size());
      for (size_t k = 0; k < alone.placements.size(); ++k) {
        EXPECT_TRUE(alone.placements[k].X_WO.isApprox(with.placements[k].X_WO, 0.0));
        EXPECT_EQ(alone.placements[k].click_distance, with.placements[k].click_distance);
        EXPECT_EQ(alone.placements[k].at_click, with.placements[k].at_click);
        EXPECT_EQ(alone.placements[k].margin, with.placements[k].margin);
      }
      EXPECT_EQ(alone.rejected, with.rejected);
      EXPECT_EQ(alone.evaluated, with.evaluated);
      rays_alone += alone.rays;
      rays_memo += with.rays;
    }
    // (the first feasible candidate is at the click here: only `all` reaches the others)
    if (all) {
      EXPECT_GT(memo.size(), 0u);
      EXPECT_LT(rays_memo, rays_alone);
    }
  }
}

// ---- real data (skipped where ../shared/datasets is absent) ----

TEST(PlacementRealData, TheStabilityAndHeldOffBoundsChangeNoAnswerOnWebModels) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets not found";
  }
  LoadOptions small;
  small.longest_side = 0.2;
  const auto load = [&](const char* name) {
    return load_placement_model((*root / name).string(),
                                std::string(name).rfind("psb", 0) == 0 ? small : LoadOptions{});
  };
  const auto shelf = prepare((*root / "scenes/morse/furnitures/Shelf_1.off").string());
  const auto table = prepare("gen:table");
  const Eigen::Vector3d p_WTable(0.0, 0.0, 0.75), p_WShelf(5.170545, 2.766317, 0.379496);
  for (const char* name : {"psb/sword2.off", "psb/vase3.off", "psb/head1.off",
                           "psb/desk_chair4.off", "ycb/025_mug.ply"}) {
    const auto object = load(name);
    expect_bound_changes_no_answer(*object, *table, p_WTable);
    expect_bound_changes_no_answer(*object, *shelf, p_WShelf);
  }
  // (objects with parts that hold them off their clusters: the bound is put to the test)
  int64_t spared = 0;
  for (const char* name : {"psb/race_car7.off", "psb/head0.off", "psb/desk_chair4.off"}) {
    const auto object = load(name);
    spared += expect_held_off_changes_no_answer(*object, *table, p_WTable);
    spared += expect_held_off_changes_no_answer(*object, *shelf, p_WShelf);
  }
  EXPECT_GT(spared, 0);
}

TEST(PlacementRealData, TheYcbMugHangsByItsHandleOnAThinBar) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets not found";
  }
  const auto mug = prepare((*root / "ycb/025_mug.ply").string());
  const auto bar = prepare("gen:bar_on_posts:bar=0.003,post=0.003");
  PlacementOptions options;
  options.all = true;
  const Eigen::Vector3d click(0.05, 0.0, 0.3);
  const PlacementResult r = place(*mug, *bar, click, options);
  // one hangs upright by a patch inside the handle (on +x, its opening about x = 0.033,
  // z = 0.041), facing down into the opening, not CONVEX, with the CoG below the bar (others
  // hook the bar with the rim or hang upside down)
  const Eigen::Vector3d opening(0.033, 0.015, 0.041);
  const Cluster* upright = nullptr;
  for (const Placement& p : r.placements) {
    const Cluster& k = contact_of(*mug, p);
    if (p.kind == PlacementKind::kHang && k.p_MC.x() > 0.02 && k.n_M.z() < -0.9) {
      EXPECT_GT((opening - k.p_MC).dot(k.n_M), 0.0);
      EXPECT_NE(k.convexity, Convexity::kConvex);
      EXPECT_LT(cog_W(*mug, p).z(), 0.3);
      upright = &k;
    }
  }
  ASSERT_NE(upright, nullptr) << r.note;
  const Cluster& k = *upright;
  // that patch alone, given by a point on it
  options.contact_points_O = {k.p_MC};
  const PlacementResult given = place(*mug, *bar, click, options);
  EXPECT_TRUE(std::any_of(given.placements.begin(), given.placements.end(),
                          [](const Placement& p) { return p.kind == PlacementKind::kHang; }));
}

TEST(PlacementRealData, ACanOnTheCapturedTableAtAFreeSpotAndNotWhereTheMugIs) {
  const auto root = shared_datasets();
  if (!root) {
    GTEST_SKIP() << "shared datasets not found";
  }
  // the stereo cloud is in the camera's frame: gravity against the table's normal
  const auto can = prepare((*root / "ycb/005_tomato_soup_can.ply").string());
  const auto cloud = prepare((*root / "clouds/table_scene_mug_stereo_textured.pcd").string());
  PlacementOptions options;
  options.gravity_W = Eigen::Vector3d(-0.0156, 0.8367, 0.5475);
  // a free spot on the table: the can stands on an end, over the click
  const PlacementResult free_spot = place(*can, *cloud, {0.244, 0.029, 0.931}, options);
  ASSERT_EQ(free_spot.placements.size(), 1u) << free_spot.note;
  const Placement& p = free_spot.placements[0];
  EXPECT_TRUE(p.at_click);
  EXPECT_GT(std::abs(contact_of(*can, p).n_M.z()), 0.99);
  // (the margin of the rim it settles on: the scan's base rocks 2.5 degrees off its fitted plane
  // onto the rim, measured 16.5 mm from the CoG line)
  EXPECT_GT(p.margin, 0.01);
  // just in front of the captured mug, on the table: the can's base collides with the mug
  options.contact_points_O = {Eigen::Vector3d(-0.0093, 0.0842, 0.0)};
  options.all = true;
  const PlacementResult at_mug = place(*can, *cloud, {0.061, 0.14, 0.752}, options);
  EXPECT_TRUE(at_mug.placements.empty());
  EXPECT_EQ(at_mug.rejected[size_t(PlacementTest::kCollision)], at_mug.candidates);
  // the same base at the free spot is fine
  const PlacementResult base_free = place(*can, *cloud, {0.244, 0.029, 0.931}, options);
  EXPECT_GE(int64_t(base_free.placements.size()), base_free.candidates - 2);
  EXPECT_EQ(base_free.rejected[size_t(PlacementTest::kCollision)], 0);
}

}  // namespace
}  // namespace plinth
