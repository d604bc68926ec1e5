// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/sweep_spec_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "engine/error.h"
#include "engine/model.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

constexpr double kDegree = M_PI / 180;

std::string file_text(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), {}};
}

// the example in datasets/sweeps reads as its comments say, and the README shows it verbatim
TEST(SweepSpecFile, TheExampleReadsAsDocumented) {
  const std::string example = std::string(PLINTH_SWEEPS) + "/example.yaml";
  const SweepSpecFile file = read_sweep_spec(example);
  const SweepSpec& spec = file.spec;
  ASSERT_EQ(spec.objects.size(), 3u);
  EXPECT_EQ(spec.objects[0].source, "gen:cube");
  EXPECT_TRUE(spec.objects[0].contact_points_O.empty());
  ASSERT_EQ(spec.objects[2].contact_points_O.size(), 1u);
  ASSERT_TRUE(spec.objects[2].X_OT.has_value());
  EXPECT_NEAR(spec.objects[2].X_OT->translation().z(), 0.09, 1e-12);
  EXPECT_NEAR((spec.objects[2].X_OT->linear() * Eigen::Vector3d::UnitZ()).z(), -1, 1e-12);
  ASSERT_EQ(spec.envs.size(), 2u);
  EXPECT_TRUE(spec.envs[0].parts.empty());
  EXPECT_EQ(spec.envs[1].source, "two tables");
  ASSERT_EQ(spec.envs[1].parts.size(), 2u);
  EXPECT_NEAR(spec.envs[1].parts[1].X_WP.translation().x(), 1.4, 1e-12);
  EXPECT_NEAR((spec.envs[1].parts[1].X_WP.linear() * Eigen::Vector3d::UnitX()).y(), 1, 1e-12);
  EXPECT_EQ(spec.clicks.kind, ClickSet::Kind::kGrid);
  EXPECT_EQ(spec.clicks.spacing, 0.15);
  ASSERT_TRUE(spec.clicks.region.has_value());
  EXPECT_EQ(spec.clicks.region->max().x(), 0.6);
  ASSERT_TRUE(spec.place.reach.has_value());
  EXPECT_NEAR(spec.place.reach->X_WB.translation().y(), -0.7, 1e-12);
  EXPECT_EQ(spec.place.reach->arm->chain().dof(), 6);
  EXPECT_FALSE(spec.place.clearance);
  EXPECT_NEAR(spec.place.min_tip_angle, 8 * kDegree, 1e-12);
  EXPECT_EQ(spec.batch, 32);
  // outputs beside the spec
  EXPECT_EQ(file.db, std::string(PLINTH_SWEEPS) + "/example.db");
  EXPECT_EQ(file.csv, std::string(PLINTH_SWEEPS) + "/example.csv");
  EXPECT_TRUE(file.jsonl.empty());
  EXPECT_THAT(file_text(PLINTH_README), HasSubstr(file_text(example)));
}

// every key the reader knows, with values other than the defaults
TEST(SweepSpecFile, EveryKeyReachesTheSweep) {
  const std::filesystem::path folder = test::temp_dir();
  test::write_file("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  test::write_file("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  setenv("PLINTH_SPEC_TEST_DIR", folder.c_str(), 1);
  const SweepSpecFile file = parse_sweep_spec(R"(
objects:
  - path: "*.off"
    scale: 2
  - path: ${PLINTH_SPEC_TEST_DIR}/a.off
    longest_side: 0.3
environments:
  - path: gen:shelf
    scale: 1.5
    clicks: {grid: 0.2, region: {min: [0, 0, 0.5], max: [1, 1, 1]}}
clicks: {random: 7, seed: 9, max_slope: 20}
placement:
  yaw_steps: 8
  all: true
  full_support: true
  gravity: [0, 0, -9.81]
  min_margin: 0.002
  friction: 0.5
  lift_margin: 0.002
  time_limit: 2.5
  click_radius: 0.05
  click_tolerance: 0.03
  inclusion_tolerance: 0
  contacts: [[0, 0, 0]]
load: {weld_tolerance: 0.0001, parts: keep, strict: true}
cache: cache
threads: 3
output: {jsonl: out/jobs.jsonl}
)",
                                              "spec.yaml", folder);
  const SweepSpec& spec = file.spec;
  ASSERT_EQ(spec.objects.size(), 3u);  // the glob's two files, then the third entry
  EXPECT_EQ(spec.objects[0].source, (folder / "a.off").string());
  EXPECT_EQ(spec.objects[1].source, (folder / "b.off").string());
  EXPECT_EQ(spec.objects[1].load.scale, 2);
  EXPECT_EQ(spec.objects[2].load.longest_side, 0.3);
  EXPECT_EQ(spec.objects[2].load.scale, 1);
  EXPECT_EQ(spec.objects[2].load.parts, PartMode::kKeep);
  EXPECT_TRUE(spec.objects[2].load.strict);
  EXPECT_EQ(spec.envs[0].load.scale, 1.5);
  EXPECT_EQ(spec.envs[0].load.weld_tolerance, 0.0001);
  ASSERT_TRUE(spec.envs[0].clicks.has_value());
  EXPECT_EQ(spec.envs[0].clicks->spacing, 0.2);
  EXPECT_EQ(spec.envs[0].clicks->region->min().z(), 0.5);
  EXPECT_EQ(spec.clicks.kind, ClickSet::Kind::kRandom);
  EXPECT_EQ(spec.clicks.count, 7);
  EXPECT_EQ(spec.clicks.seed, 9u);
  EXPECT_NEAR(spec.clicks.max_slope, 20 * kDegree, 1e-12);
  EXPECT_EQ(spec.place.yaw_steps, 8);
  EXPECT_TRUE(spec.place.all);
  EXPECT_TRUE(spec.place.full_support);
  EXPECT_EQ(spec.place.gravity_W.z(), -9.81);
  EXPECT_EQ(spec.place.min_margin, 0.002);
  EXPECT_EQ(spec.place.friction, 0.5);
  EXPECT_EQ(spec.place.lift_margin, 0.002);
  EXPECT_EQ(spec.place.time_limit_s, 2.5);
  EXPECT_EQ(spec.place.click_radius, 0.05);
  EXPECT_EQ(spec.place.click_tolerance, 0.03);
  EXPECT_EQ(spec.place.inclusion_tolerance, 0);
  EXPECT_EQ(spec.place.contact_points_O.size(), 1u);
  EXPECT_FALSE(spec.place.reach.has_value());
  EXPECT_EQ(spec.cache_dir, folder / "cache");
  EXPECT_EQ(file.threads, 3);
  EXPECT_EQ(file.jsonl, (folder / "out" / "jobs.jsonl").string());
  EXPECT_TRUE(file.db.empty());
}

// unknown keys, bad values and missing keys: errors naming the file and the key
// (found by the sweep_spec fuzzer: a name longer than a path may be threw a filesystem error)
TEST(SweepSpecFile, NamesTooLongForAPathAreModelsThatFailToLoadNotCrashes) {
  const std::string name = "gen:" + std::string(5000, 'a');
  const SweepSpecFile file = parse_sweep_spec(
      "objects: [" + name + "]\nenvironments: [gen:table]\n", "long.yaml", test::temp_dir());
  ASSERT_EQ(file.spec.objects.size(), 1u);
  EXPECT_EQ(file.spec.objects[0].source, name);
  const std::string path = (test::temp_dir() / (std::string(5000, 'b') + ".off")).string();
  try {
    load_model(path);
    ADD_FAILURE() << "a path too long loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
  }
}

TEST(SweepSpecFile, TheSizeCapsReachEveryModel) {
  const SweepSpecFile file = parse_sweep_spec(
      "objects: [gen:cube]\nenvironments: [gen:table]\n"
      "load: {max_triangles: 1000, max_vertices: 500, max_memory: 0.5}\n",
      "caps.yaml", test::temp_dir());
  for (const auto* list : {&file.spec.objects, &file.spec.envs}) {
    ASSERT_EQ(list->size(), 1u);
    EXPECT_EQ(list->front().load.max_triangles, 1000);
    EXPECT_EQ(list->front().load.max_vertices, 500);
    EXPECT_EQ(list->front().load.max_memory, int64_t(1) << 29);
  }
}

TEST(SweepSpecFile, UnknownKeysAndBadValuesNameTheKey) {
  const std::string minimal = "objects: [gen:cube]\nenvironments: [gen:table]\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {minimal + "clickz: grid:0.1\n", "clickz: unknown key"},
      {minimal + "placement: {yaw_step: 4}\n", "placement.yaw_step: unknown key"},
      {minimal + "placement: {yaw_steps: 0}\n", "placement.yaw_steps: must be a whole number"},
      {minimal + "placement: {yaw_steps: 2.5}\n", "placement.yaw_steps: must be a whole number"},
      {minimal + "placement: {all: maybe}\n", "placement.all: must be true or false"},
      {minimal + "placement: {gravity: [0, 0]}\n", "placement.gravity: must be a point"},
      {minimal + "placement: {gravity: [0, 0, 0]}\n", "placement.gravity: must not be zero"},
      {minimal + "placement: {friction: -1}\n", "placement.friction: must be a number from 0"},
      {minimal + "placement: {inclusion_tolerance: 2}\n", "placement.inclusion_tolerance"},
      {minimal + "placement: {time_limit: 0}\n", "placement.time_limit: must be a positive"},
      {minimal + "clicks: grid:x\n", "clicks: clicks: the grid spacing 'x' is not a number"},
      {minimal + "clicks: {grid: 0.1, random: 3}\n", "clicks: give one of grid, random"},
      {minimal + "clicks: {random: 3, region: {min: [0,0,0], max: [1,1,1]}}\n",
       "clicks.region: bounds a grid only"},
      {minimal + "clicks: {grid: 0.1, region: {min: [1,0,0], max: [0,1,1]}}\n",
       "clicks.region: min must lie below max"},
      {minimal + "clicks: {grid: 0.1, seed: 3}\n", "clicks.seed: seeds random clicks only"},
      {"objects: [gen:cube]\nenvironments: [{path: gen:table, clicks: {grid: 0}}]\n",
       "environments[0].clicks.grid: must be a positive number"},
      {minimal + "batch: 0\n", "batch: must be a whole number from 1"},
      {minimal + "load: {parts: glue}\n", "load.parts: must be merge or keep"},
      {minimal + "load: {max_triangles: 0}\n", "load.max_triangles: must be a whole number from 1"},
      {minimal + "load: {max_memory: -2}\n", "load.max_memory: must be a positive number"},
      {minimal + "output: {db: [a]}\n", "output.db: must be a text"},
      {minimal + "robot: {base: [0, 0, 0]}\n", "robot: needs urdf"},
      {minimal + "robot: {urdf: none.urdf}\n", "none.urdf"},
      {"objects: [gen:cube]\n", "environments: missing"},
      {"environments: [gen:table]\n", "objects: missing"},
      {"objects: []\nenvironments: [gen:table]\n", "objects: must be a list of at least one"},
      {"objects: [{path: gen:cube, scale: 2, longest_side: 1}]\nenvironments: [gen:table]\n",
       "objects[0]: give scale or longest_side, not both"},
      {"objects: [{path: gen:cube, scale: -2}]\nenvironments: [gen:table]\n",
       "objects[0].scale: must be a positive number"},
      {"objects: [{scale: 2}]\nenvironments: [gen:table]\n", "objects[0]: needs a path"},
      {"objects: [{path: gen:cube, grasp: [0, 0, 0]}]\nenvironments: [gen:table]\n",
       "objects[0].grasp takes 6"},
      {"objects: [{path: gen:cube, grasp: [0, 0, 0, 0, 0, 0]}]\nenvironments: [gen:table]\n",
       "a grasp is given but no robot"},
      {"objects: [{path: gen:cube, contacts: [[0, 0]]}]\nenvironments: [gen:table]\n",
       "objects[0].contacts[0]: must be a point"},
      {"objects: [nothing*.off]\nenvironments: [gen:table]\n",
       "nothing*.off: the pattern matches no file"},
      {"objects: [\"${PLINTH_NO_SUCH_VARIABLE}/a.off\"]\nenvironments: [gen:table]\n",
       "objects[0]: '${PLINTH_NO_SUCH_VARIABLE}/a.off' names ${PLINTH_NO_SUCH_VARIABLE}"},
      {minimal + "environments: [gen:shelf]\n", "environments: given twice"},
      {"objects: [gen:cube]\nenvironments: [{scene: []}]\n",
       "environments[0].scene: must be a list of at least one part"},
      {"objects: [gen:cube]\nenvironments: [{scene: [{path: gen:table, pose: [1, 2]}]}]\n",
       "environments[0].scene[0].pose takes 3, 4 or 6"},
      {"objects: [gen:cube]\nenvironments: [{scene: [{path: gen:table, turn: 3}]}]\n",
       "environments[0].scene[0].turn: unknown key"},
      {"objects: [gen:cube]\nenvironments: [{path: gen:table, name: t}]\n",
       "environments[0].name: names a composed scene only"},
      {"- a\n- b\n", "the spec: must be a map of keys"},
      // (found by the sweep_spec fuzzer: a list as a key threw yaml-cpp's own exception)
      {"objects: [gen:cube]\nenvironments: [{scene: [{[1, 2]: gen:table}]}]\n",
       "environments[0].scene[0]: has a key that is not a word"},
      {"? [objects]\n: [gen:cube]\nenvironments: [gen:table]\n",
       "the spec: has a key that is not a word"},
      {"objects: [gen:cube\n", "not valid YAML: line"},
  };
  for (const auto& [yaml, expected] : cases) {
    try {
      parse_sweep_spec(yaml, "bad.yaml", test::temp_dir());
      ADD_FAILURE() << "no error for:\n" << yaml;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(expected)) << yaml;
      // (a robot file that cannot be read is the file named)
      if (expected != "none.urdf") {
        EXPECT_THAT(e.what(), HasSubstr("bad.yaml: ")) << yaml;
      }
    }
  }
  // a file that is not there
  EXPECT_THROW(read_sweep_spec(test::temp_dir() / "none.yaml"), InputError);
}

}  // namespace
}  // namespace plinth
