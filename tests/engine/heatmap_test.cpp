// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/heatmap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/error.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

// a plate 0.5 m square with a 0.12 m square hole through its centre, top at z = 0.02
constexpr double kPlate = 0.25, kHole = 0.06, kTop = 0.02;
constexpr double kCube = 0.06;  // the cube's side

std::shared_ptr<const PlacementModel> prepared(const std::string& source) {
  return load_placement_model(source);
}

// the centre of cell (i, j)
Eigen::Vector2d centre(const Heatmap& map, int i, int j) {
  return map.view.lo + map.resolution * Eigen::Vector2d(j + 0.5, i + 0.5);
}

// how far a point of the plate's top lies from its edges and the hole's, along the axes (the
// distance a square of the cube's yaws needs), negative off the top
double chebyshev_inside(const Eigen::Vector2d& p) {
  const double ax = std::abs(p.x()), ay = std::abs(p.y());
  const double to_outer = kPlate - std::max(ax, ay);
  const double to_hole = std::max(ax, ay) - kHole;
  return std::min(to_outer, to_hole);
}

// the length of [a0, a1] inside [b0, b1]
double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// the fraction of the cube's footprint centred at p (any of its yaws: turns of 90 degrees)
// that lies off the plate's top: past its edges or over the hole
double footprint_off(const Eigen::Vector2d& p) {
  const double h = kCube / 2;
  const double on_plate = overlap(p.x() - h, p.x() + h, -kPlate, kPlate) *
                          overlap(p.y() - h, p.y() + h, -kPlate, kPlate);
  const double over_hole =
      overlap(p.x() - h, p.x() + h, -kHole, kHole) * overlap(p.y() - h, p.y() + h, -kHole, kHole);
  return 1.0 - (on_plate - over_hole) / (kCube * kCube);
}

// the cube's heatmap on the plate
Heatmap cube_on_plate(bool full_support) {
  HeatmapOptions options;
  options.resolution = 0.01;
  options.place.full_support = full_support;
  options.place.clearance = false;
  // (a margin alone: the cells next to an edge hold the cube with its CoG 5 mm inside, which
  // the default tip angle of 8 degrees, 4.2 mm at its CoG's height, leaves to sampling)
  options.place.min_tip_angle = 0;
  return compute_heatmap(prepared("gen:cube:side=0.06"),
                         prepared("gen:plate_with_hole:size=0.5,hole=0.12"), options);
}

TEST(Heatmap, ACubeOnAPlateWithAHoleFitsWhereItsCoGIsOverThePlate) {
  const Heatmap map = cube_on_plate(false);
  ASSERT_EQ(map.width, 50);
  ASSERT_EQ(map.height, 50);
  int on_plate = 0;
  for (int i = 0; i < map.height; ++i) {
    for (int j = 0; j < map.width; ++j) {
      const size_t k = size_t(i) * size_t(map.width) + size_t(j);
      const Eigen::Vector2d c = centre(map, i, j);
      SCOPED_TRACE(std::to_string(c.x()) + ", " + std::to_string(c.y()));
      if (chebyshev_inside(c) > 0) {
        // over the plate: a placement, its margin up to half the cube's side
        ++on_plate;
        EXPECT_EQ(map.verdict[k], CellVerdict::kNone);
        EXPECT_GT(map.value[k], 0.002);
        EXPECT_LE(map.value[k], kCube / 2 + 1e-6);
        EXPECT_NEAR(map.p_W[k].z(), kTop, 1e-6);
      } else {
        // over the hole or off the plate: nothing under the CoG
        EXPECT_EQ(map.verdict[k], CellVerdict::kNoSurface);
        EXPECT_TRUE(std::isnan(map.value[k]));
      }
    }
  }
  EXPECT_EQ(on_plate, 50 * 50 - 12 * 12);
  EXPECT_EQ(map.counts[size_t(CellVerdict::kNone)], on_plate);
  EXPECT_EQ(map.counts[size_t(CellVerdict::kNoSurface)], 12 * 12);
}

TEST(Heatmap, WithFullSupportABandOfHalfTheCubeAlongTheEdgesAndTheHoleIsRejected) {
  const Heatmap map = cube_on_plate(true);
  int band = 0, inner = 0;
  for (int i = 0; i < map.height; ++i) {
    for (int j = 0; j < map.width; ++j) {
      const size_t k = size_t(i) * size_t(map.width) + size_t(j);
      const Eigen::Vector2d c = centre(map, i, j);
      if (chebyshev_inside(c) <= 0) {
        EXPECT_EQ(map.verdict[k], CellVerdict::kNoSurface);
        continue;
      }
      // the cube overhangs where its CoG is nearer an edge than half its side: rejected where
      // more of it is off than the inclusion test lets land off (10% of its samples, which weigh
      // its rim: 16% of its area at a corner passes), held where all of it is on the plate
      const double off = footprint_off(c);
      if (off > 0.2) {
        ++band;
        EXPECT_LT(chebyshev_inside(c), kCube / 2);
        EXPECT_EQ(map.verdict[k], CellVerdict::kInclusion) << off;
        EXPECT_TRUE(std::isnan(map.value[k]));
      } else if (off == 0) {
        ++inner;
        EXPECT_EQ(map.verdict[k], CellVerdict::kNone) << off;
        EXPECT_FALSE(std::isnan(map.value[k]));
      }
    }
  }
  EXPECT_GT(band, 300);
  EXPECT_GT(inner, 1000);
}

TEST(Heatmap, TheYawsValueCountsTheFeasiblePosesAtEachCell) {
  HeatmapOptions options;
  options.resolution = 0.1;
  options.value = HeatmapValue::kPoses;
  options.place.clearance = false;
  const Heatmap map = compute_heatmap(prepared("gen:cube"), prepared("gen:table"), options);
  // the table top (1.2 by 0.8) seen from above: the cube fits on each of its 6 faces at 4 yaws
  // wherever it is 5 cm from the edge, which every cell centre is
  ASSERT_EQ(map.width, 12);
  ASSERT_EQ(map.height, 8);
  for (size_t k = 0; k < map.value.size(); ++k) {
    EXPECT_EQ(map.value[k], 24.0);
  }
}

TEST(Heatmap, AShelfLevelsViewShowsThatLevelsBoardAlone) {
  const auto shelf = prepared("gen:shelf");  // 0.8 wide, 0.3 deep, 4 boards 0.02 thick
  const std::vector<double> levels = supporting_levels(*shelf, {0, 0, -1}, 0.5, 0.01);
  ASSERT_GE(levels.size(), 4u);
  HeatmapOptions options;
  options.resolution = 0.02;
  options.place.clearance = false;
  options.level = levels[1] + 0.01;  // near the second level
  const Heatmap map = compute_heatmap(prepared("gen:cube:side=0.05"), shelf, options);
  ASSERT_TRUE(map.view.level);
  EXPECT_EQ(*map.view.level, levels[1]);
  EXPECT_LT(map.view.cut, levels[2]);
  // every surface cell lies on that level's board, and they cover its area
  int64_t surface = 0;
  for (size_t k = 0; k < map.p_W.size(); ++k) {
    if (map.verdict[k] != CellVerdict::kNoSurface) {
      ++surface;
      EXPECT_NEAR(map.p_W[k].z(), levels[1], 1e-6);
    }
  }
  const double board_cells = 0.76 * 0.3 / (0.02 * 0.02);
  EXPECT_NEAR(double(surface), board_cells, 0.1 * board_cells);
  EXPECT_GT(map.counts[size_t(CellVerdict::kNone)], surface / 2);
  // the view from above the whole shelf sees only the top
  options.level.reset();
  const Heatmap top = compute_heatmap(prepared("gen:cube:side=0.05"), shelf, options);
  for (size_t k = 0; k < top.p_W.size(); ++k) {
    if (top.verdict[k] != CellVerdict::kNoSurface) {
      EXPECT_GT(top.p_W[k].z(), levels.back() - 0.03);
    }
  }
  // a height far from every level is an error listing them
  options.level = levels[1] + 0.1;
  try {
    compute_heatmap(prepared("gen:cube"), shelf, options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("levels are at"), std::string::npos) << e.what();
  }
}

TEST(Heatmap, TheJsonHasARowPerGridLineAndCountsThatMatchIt) {
  HeatmapOptions options;
  options.resolution = 0.05;
  options.place.full_support = true;
  options.place.clearance = false;
  const Heatmap map = compute_heatmap(prepared("gen:cube:side=0.06"),
                                      prepared("gen:plate_with_hole:size=0.5,hole=0.12"), options);
  const nlohmann::json j = heatmap_json(map);
  ASSERT_EQ(j["height"].get<int>(), map.height);
  ASSERT_EQ(j["values"].size(), size_t(map.height));
  ASSERT_EQ(j["rejected_by"].size(), size_t(map.height));
  std::map<std::string, int64_t> tally;
  for (int i = 0; i < map.height; ++i) {
    ASSERT_EQ(j["values"][i].size(), size_t(map.width));
    for (int j_ = 0; j_ < map.width; ++j_) {
      const std::string v = j["rejected_by"][i][j_];
      ++tally[v];
      EXPECT_EQ(v == "none", !j["values"][i][j_].is_null());
    }
  }
  for (const auto& [name, n] : j["counts"].items()) {
    EXPECT_EQ(tally[name], n.get<int64_t>()) << name;
  }
  EXPECT_GT(tally["none"], 0);
  EXPECT_GT(tally["inclusion"], 0);
  EXPECT_GT(tally["no_surface"], 0);
  EXPECT_DOUBLE_EQ(j["origin"][0].get<double>(), -0.25);
}

TEST(Heatmap, AStoreKeepsTheCellsSoARerunComputesNothing) {
  HeatmapOptions options;
  options.resolution = 0.05;
  options.place.clearance = false;
  options.db = test::temp_dir() / "heatmap.db";
  const auto cube = prepared("gen:cube"), table = prepared("gen:table");
  const Heatmap first = compute_heatmap(cube, table, options);
  SweepProgress last;
  const Heatmap again =
      compute_heatmap(cube, table, options, [&](const SweepProgress& p) { last = p; });
  EXPECT_EQ(last.skipped, last.total);
  EXPECT_GT(last.total, 300);
  EXPECT_EQ(heatmap_json(first)["values"], heatmap_json(again)["values"]);
  // another object is another sweep: the store says so
  EXPECT_THROW(compute_heatmap(prepared("gen:cube:side=0.05"), table, options), InputError);
}

TEST(Heatmap, ARegionMapsOnlyItsPartOfTheView) {
  HeatmapOptions options;
  options.resolution = 0.05;
  options.region = Eigen::AlignedBox2d(Eigen::Vector2d(0.0, -0.1), Eigen::Vector2d(2.0, 0.1));
  const Heatmap map = compute_heatmap(prepared("gen:cube"), prepared("gen:table"), options);
  // the table's top is 1.2 by 0.8 about the origin: x from 0 to 0.6, y from -0.1 to 0.1
  EXPECT_EQ(map.width, 12);
  EXPECT_EQ(map.height, 4);
  EXPECT_NEAR(map.view.lo.x(), 0.0, 1e-9);
  EXPECT_EQ(map.counts[size_t(CellVerdict::kNone)], 12 * 4);  // the last column 2.5 cm inside
  options.region = Eigen::AlignedBox2d(Eigen::Vector2d(5, 5), Eigen::Vector2d(6, 6));
  EXPECT_THROW(compute_heatmap(prepared("gen:cube"), prepared("gen:table"), options),
               std::invalid_argument);
}

TEST(Heatmap, BadInputIsAClearError) {
  HeatmapOptions options;
  options.resolution = 0;
  EXPECT_THROW(compute_heatmap(prepared("gen:cube"), prepared("gen:table"), options),
               std::invalid_argument);
  options.resolution = 1e-4;  // 12,000 by 8,000 cells
  EXPECT_THROW(compute_heatmap(prepared("gen:cube"), prepared("gen:table"), options),
               std::invalid_argument);
  options.resolution = 0.1;
  options.place.contact_points_O = {{5, 5, 5}};
  try {
    compute_heatmap(prepared("gen:cube"), prepared("gen:table"), options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gen:cube");
  }
}

}  // namespace
}  // namespace plinth
