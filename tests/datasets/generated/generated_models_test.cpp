// SPDX-License-Identifier: GPL-3.0-or-later
#include "datasets/generated/generated_models.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "datasets/generated/revolve.h"
#include "engine/model.h"

namespace plinth {
namespace {

using std::numbers::pi;

struct Expect {
  const char* spec;
  double volume;
  double area;  // < 0: not checked exactly
  int64_t genus;
};

// analytic values, derived by hand for the default parameters (see each generator's docs)
const Expect kExpected[] = {
    {"cube", 0.1 * 0.1 * 0.1, 6 * 0.01, 0},
    {"box", 0.2 * 0.1 * 0.05, 2 * (0.02 + 0.01 + 0.005), 0},
    // L of foot 0.2, height 0.15, thickness 0.03, depth 0.05: section 0.2*0.03 + 0.12*0.03
    {"l_shape", 0.0096 * 0.05, 2 * 0.0096 + 2 * (0.2 + 0.15) * 0.05, 0},
    // 0.3 x 0.2 x 0.05 less its 0.28 x 0.18 x 0.04 inside
    {"open_tray", 0.003 - 0.28 * 0.18 * 0.04,
     0.06 + 2 * 0.5 * 0.05 + (0.06 - 0.28 * 0.18) + 2 * (0.28 + 0.18) * 0.04 + 0.28 * 0.18, 0},
    {"cylinder", gen::ngon_area(0.04, 32) * 0.1,
     2 * gen::ngon_area(0.04, 32) + 32 * 2 * 0.04 * std::sin(pi / 32) * 0.1, 0},
    // top 1.2 x 0.8 x 0.04 on four 0.05 x 0.05 x 0.71 legs
    {"table", 1.2 * 0.8 * 0.04 + 4 * 0.0025 * 0.71, 2 * 0.96 + 2 * 2.0 * 0.04 + 4 * 4 * 0.05 * 0.71,
     0},
    // body 0.2 x 0.08 x 0.06, legs 0.02 x 0.02 x 0.06, head 0.05 cube flush with the front
    {"four_legged", 0.2 * 0.08 * 0.06 + 4 * 0.0004 * 0.06 + 0.05 * 0.05 * 0.05,
     2 * (0.016 + 0.012 + 0.0048) + 4 * 4 * 0.02 * 0.06 + 4 * 0.0025, 0},
    {"bar_on_posts", 0.6 * 0.02 * 0.02 + 2 * 0.02 * 0.02 * 0.28, -1, 0},
    // two 0.02 x 0.3 x 1.2 sides, four 0.76 x 0.3 x 0.02 boards: three openings
    {"shelf", 2 * 0.02 * 0.3 * 1.2 + 4 * 0.76 * 0.3 * 0.02, -1, 3},
    {"plate_with_hole", (0.09 - 0.01) * 0.02, 2 * 0.08 + 4 * 0.3 * 0.02 + 4 * 0.1 * 0.02, 1},
    {"tilted_plane", 0.6 * 0.4 * 0.01, 2 * (0.24 + 0.006 + 0.004), 0},
    // a 0.6 x 0.05 x 0.6 wall and a 0.6 x 0.05 x 0.02 ledge on its front
    {"wall_ledge", 0.6 * 0.05 * 0.6 + 0.6 * 0.05 * 0.02,
     2 * (0.6 * 0.05 + 0.6 * 0.6 + 0.05 * 0.6) + 2 * 0.6 * 0.05 + 2 * 0.05 * 0.02, 0},
};

TEST(GeneratedModels, VolumesAreasAndGenusMatchTheirFormulas) {
  for (const Expect& e : kExpected) {
    const Model m = load_model(std::string("gen:") + e.spec);
    SCOPED_TRACE(e.spec);
    ASSERT_TRUE(m.stats.closed);
    EXPECT_EQ(m.repairs.flipped_faces, 0) << "generators wind outward";
    EXPECT_EQ(m.repairs.welded_vertices, 0);
    EXPECT_NEAR(*m.stats.volume, e.volume, 1e-12);
    if (e.area >= 0) {
      EXPECT_NEAR(m.stats.area, e.area, 1e-12);
    }
    EXPECT_EQ(m.stats.genus, e.genus);
    EXPECT_NEAR(m.stats.bbox_min.z(), 0.0, 1e-12) << "models sit on z = 0";
  }
}

TEST(GeneratedModels, MugHasGenusOneAndItsHandleVolume) {
  const Model m = load_model("gen:mug");
  ASSERT_TRUE(m.stats.closed);
  EXPECT_EQ(m.stats.genus, 1);
  EXPECT_EQ(m.stats.components, 1);
  // body: outer prism less the cavity; handle by Pappus: section x centre-line length
  const double body = gen::ngon_area(0.04, 32) * 0.1 - gen::ngon_area(0.035, 32) * 0.092;
  const double section = 2 * 0.04 * std::sin(pi / 32) * 0.01;
  const double handle = section * pi * 0.02;
  EXPECT_NEAR(*m.stats.volume, body + handle, 0.02 * handle);
  // the handle sticks out along +x
  EXPECT_GT(m.stats.bbox_max.x(), 0.04 + 0.02);
  EXPECT_NEAR(m.stats.bbox_min.x(), -0.04 * std::cos(pi / 32), 1e-9);
}

TEST(GeneratedModels, TiltedPlaneIsTurnedByItsAngle) {
  const Model m = load_model("gen:tilted_plane:angle=30");
  const double height = (m.stats.bbox_max - m.stats.bbox_min).z();
  // a 0.4 m wide, 0.01 m thick slab turned by 30 degrees about x
  EXPECT_NEAR(height, 0.4 * std::sin(pi / 6) + 0.01 * std::cos(pi / 6), 1e-12);
}

TEST(GeneratedModels, ParametersChangeTheShape) {
  const Model m = load_model("gen:plate_with_hole:size=1,hole=0.5,thickness=0.1");
  EXPECT_NEAR(*m.stats.volume, (1 - 0.25) * 0.1, 1e-12);
  EXPECT_EQ(load_model("gen:shelf:levels=6").stats.genus, 5);
  EXPECT_THROW(load_model("gen:shelf:levels=2.5"), std::exception);
  EXPECT_THROW(load_model("gen:table:leg=0.7"), std::exception);
}

TEST(GeneratedModels, EveryRegisteredModelIsCovered) {
  for (const gen::GeneratorInfo& g : gen::generators()) {
    bool found = g.name == "mug";
    for (const Expect& e : kExpected) {
      found = found || g.name == e.spec;
    }
    EXPECT_TRUE(found) << g.name << " has no analytic test";
  }
}

}  // namespace
}  // namespace plinth
