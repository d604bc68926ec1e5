// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/validation.h"

#include <gtest/gtest.h>

#include "tests/engine/test_placement.h"

namespace plinth {
namespace {

using test::prepare;

TEST(SampleClicks, LandOnUpwardFacesOnlyAndRepeatForASeed) {
  const Mesh table = load_model("gen:table").mesh;  // its only upward face: the top at 0.75
  const auto clicks = sample_clicks(table, 50, {0, 0, -1}, 30 * M_PI / 180, 7);
  ASSERT_EQ(clicks.size(), 50u);
  for (const Eigen::Vector3d& c : clicks) {
    EXPECT_NEAR(c.z(), 0.75, 1e-12);
    EXPECT_LE(std::abs(c.x()), 0.6 + 1e-12);
    EXPECT_LE(std::abs(c.y()), 0.4 + 1e-12);
  }
  EXPECT_EQ(sample_clicks(table, 50, {0, 0, -1}, 30 * M_PI / 180, 7), clicks);
  EXPECT_NE(sample_clicks(table, 50, {0, 0, -1}, 30 * M_PI / 180, 8), clicks);
  // gravity along +x: the faces facing -x, at the table's -x end (top edge and legs)
  for (const Eigen::Vector3d& c : sample_clicks(table, 20, {1, 0, 0}, 1e-3, 7)) {
    EXPECT_TRUE(std::abs(c.x() + 0.6) < 1e-9 || std::abs(c.x() + 0.55) < 1e-9 ||
                std::abs(c.x() - 0.5) < 1e-9)
        << c.transpose();
  }
  // gravity upwards: the faces facing down, under the top and under the feet
  for (const Eigen::Vector3d& c : sample_clicks(table, 20, {0, 0, 1}, 1e-3, 7)) {
    EXPECT_TRUE(std::abs(c.z() - 0.71) < 1e-9 || std::abs(c.z()) < 1e-9) << c.transpose();
  }
}

TEST(Validate, BoxesOnATableAllStayAndTheReportAddsUp) {
  const auto cube = prepare("gen:cube"), box = prepare("gen:box");
  const auto table = prepare("gen:table");
  ValidationOptions options;
  options.clicks_per_env = 4;
  options.every_placement = true;
  options.place.all = true;
  options.place.clearance = false;
  const ValidationReport r = validate({cube.get(), box.get()}, {table.get()}, options);
  EXPECT_EQ(r.queries, 8);
  EXPECT_EQ(r.empty_queries, 0);
  EXPECT_GT(r.judged, 50);
  EXPECT_EQ(r.stayed, r.judged);
  EXPECT_EQ(r.precision(), 1.0);
  EXPECT_EQ(int64_t(r.trials.size()), r.judged);  // nothing starts inside a piece
  const nlohmann::json j = validation_json({cube.get(), box.get()}, {table.get()}, r);
  EXPECT_EQ(j["judged"], r.judged);
  EXPECT_EQ(j["trials"].size(), r.trials.size());
  EXPECT_EQ(j["trials"][0]["physics"]["stays"], true);
  EXPECT_NE(validation_text({cube.get(), box.get()}, {table.get()}, r)
                .find("judged placements stay (100.00%)"),
            std::string::npos);
}

TEST(Validate, APoseThatFallsIsCountedAndListed) {
  // a cube on a 15 degree slope: the planner (friction 0.8) finds rests; a referee with
  // friction 0.2, below tan 15 degrees, sees each one slide
  const auto box = prepare("gen:box:x=0.05,y=0.05,z=0.05");
  const auto slope = prepare("gen:tilted_plane");
  ValidationOptions options;
  options.clicks_per_env = 2;
  options.place.clearance = false;
  options.referee.drop.friction = 0.2;
  const ValidationReport r = validate({box.get()}, {slope.get()}, options);
  ASSERT_GT(r.judged, 0);
  EXPECT_EQ(r.stayed, 0);
  EXPECT_NE(validation_text({box.get()}, {slope.get()}, r).find("did not stay:"),
            std::string::npos);
}

}  // namespace
}  // namespace plinth
