// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/scene_export.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "engine/error.h"
#include "engine/model.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

std::vector<Eigen::Isometry3d> two_poses() {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
  a.translation() = Eigen::Vector3d(0.1, 0.0, 0.75);
  b.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.translation() = Eigen::Vector3d(-0.2, 0.1, 0.75);
  return {a, b};
}

TEST(SceneExport, PlyHoldsTheEnvironmentAndEveryPosedCopy) {
  const Model table = load_model("gen:table");
  const Model cube = load_model("gen:cube");
  const std::string path = (test::temp_dir() / "scene.ply").string();
  export_scene(path, table.mesh, cube.mesh, two_poses());
  // read back by plinth's own PLY reader: the three pieces, apart, at the poses
  const Model back = load_model(path, LoadOptions{.parts = PartMode::kKeep});
  EXPECT_EQ(back.stats.triangles, table.stats.triangles + 2 * cube.stats.triangles);
  EXPECT_EQ(back.stats.components, 1 + 2);           // the table, two cubes
  EXPECT_NEAR(back.stats.bbox_max.z(), 0.85, 1e-6);  // the cubes' tops
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(SceneExport, GlbOpensWithItsNodesAndYUp) {
  const Model table = load_model("gen:table");
  const Model cube = load_model("gen:cube");
  const std::string path = (test::temp_dir() / "scene.glb").string();
  export_scene(path, table.mesh, cube.mesh, two_poses());
  // read back through assimp, node transforms applied: plinth's z is glTF's y
  const Model back = load_model(path, LoadOptions{.parts = PartMode::kKeep});
  EXPECT_EQ(back.stats.triangles, table.stats.triangles + 2 * cube.stats.triangles);
  EXPECT_NEAR(back.stats.bbox_max.y(), 0.85, 1e-6);
  EXPECT_NEAR(back.stats.bbox_min.y(), 0.0, 1e-6);
  EXPECT_NEAR(back.stats.bbox_max.z(), 0.4, 1e-6);  // the table's -y edge, turned to +z
}

TEST(SceneExport, UnknownExtensionAndUnwritablePathAreInputErrors) {
  const Model cube = load_model("gen:cube");
  EXPECT_THROW(export_scene((test::temp_dir() / "scene.stl").string(), cube.mesh, cube.mesh, {}),
               InputError);
  EXPECT_THROW(export_scene("/nonexistent-folder/scene.ply", cube.mesh, cube.mesh, {}), InputError);
}

}  // namespace
}  // namespace plinth
