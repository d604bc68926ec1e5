// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "engine/error.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

constexpr char kCubeOff[] = R"(OFF
8 6 0
0 0 0
2 0 0
2 2 0
0 2 0
0 0 2
2 0 2
2 2 2
0 2 2
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 2 3 7 6
4 1 2 6 5
4 3 0 4 7
)";

TEST(LoadModel, OffCubeIsClosedWithItsVolume) {
  const Model m = load_model(test::write_file("cube.off", kCubeOff));
  EXPECT_EQ(m.format, "off");
  EXPECT_EQ(m.stats.triangles, 12);
  EXPECT_EQ(m.repairs.polygons_split, 6);
  EXPECT_TRUE(m.stats.closed);
  EXPECT_EQ(m.stats.genus, 0);
  EXPECT_NEAR(*m.stats.volume, 8.0, 1e-12);
  EXPECT_NEAR(m.stats.area, 24.0, 1e-12);
  EXPECT_TRUE(m.centroid().isApprox(Eigen::Vector3d(1, 1, 1)));
  // each triangle knows its file face
  EXPECT_EQ(m.mesh.face_source[0], 0);
  EXPECT_EQ(m.mesh.face_source[11], 5);
}

TEST(LoadModel, ASceneOfPosedPartsIsOneModel) {
  const std::string cube = test::write_file("cube.off", kCubeOff);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() = Eigen::Vector3d(5, 0, 0);
  X_WP.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Model one = load_model(cube);
  LoadOptions keep;
  keep.parts = PartMode::kKeep;
  const Model scene = load_scene({{cube, Eigen::Isometry3d::Identity(), 1.0}, {cube, X_WP, 2.0}},
                                 "two cubes", keep);
  EXPECT_EQ(scene.source, "two cubes");
  EXPECT_EQ(scene.stats.triangles, 2 * one.stats.triangles);
  EXPECT_EQ(scene.stats.components, 2);
  // the second cube doubled, turned and moved: its box is [5-2*ymax, 5-2*ymin] in x
  EXPECT_NEAR(scene.stats.bbox_max.x(), 5 - 2 * one.stats.bbox_min.y(), 1e-12);
  EXPECT_NEAR(scene.stats.bbox_max.z(), 2 * one.stats.bbox_max.z(), 1e-12);
  EXPECT_NEAR(scene.stats.area, 5 * one.stats.area, 1e-9);
  // a part that cannot be read is named; a scene without parts is its name's error
  try {
    load_scene({{cube, {}, 1.0}, {(test::temp_dir() / "none.off").string(), {}, 1.0}}, "s");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.file(), ::testing::HasSubstr("none.off"));
  }
  EXPECT_THROW(load_scene({}, "empty"), InputError);
  EXPECT_THROW(load_scene({{cube, {}, -1.0}}, "s"), InputError);
}

TEST(LoadModel, AModelPastTheSizeCapsIsAnErrorNamingIt) {
  LoadOptions o;
  o.max_triangles = 100;  // the generated mug has 604
  try {
    load_model("gen:mug", o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gen:mug");
    EXPECT_NE(e.problem().find("604 triangles, more than the limit of 100"), std::string::npos)
        << e.problem();
  }
  o.max_triangles = 604;  // at the cap: loads
  EXPECT_EQ(load_model("gen:mug", o).stats.triangles, 604);
  o.max_vertices = 10;
  EXPECT_THROW(load_model("gen:mug", o), InputError);
  // a quad counts as two triangles
  const std::string quad =
      test::write_file("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  LoadOptions one;
  one.max_triangles = 1;
  EXPECT_THROW(load_model(quad, one), InputError);
  one.max_triangles = 2;
  EXPECT_EQ(load_model(quad, one).stats.triangles, 2);
}

TEST(LoadModel, AModelNeedingMoreMemoryThanTheCapIsAnErrorNamingIt) {
  // the mug's 604 triangles need about 885 KiB
  EXPECT_EQ(model_memory_estimate(604), 906000);
  LoadOptions o;
  o.max_memory = 512 << 10;
  try {
    load_model("gen:mug", o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "gen:mug");
    EXPECT_NE(e.problem().find("604 triangles, which need about 885 KiB, more than the limit of "
                               "512 KiB (--max-memory)"),
              std::string::npos)
        << e.problem();
  }
  o.max_memory = 906000;  // at the cap: loads
  EXPECT_EQ(load_model("gen:mug", o).stats.triangles, 604);
  // by default three quarters of the machine's memory: some GiB, and the mug loads
  EXPECT_GT(model_memory_limit({}), int64_t(1) << 28);
  EXPECT_EQ(load_model("gen:mug").stats.triangles, 604);
}

TEST(LoadModel, ScaleAndLongestSide) {
  const std::string path = test::write_file("cube.off", kCubeOff);
  LoadOptions o;
  o.scale = 0.5;
  EXPECT_NEAR(*load_model(path, o).stats.volume, 1.0, 1e-12);
  o.scale = 1.0;
  o.longest_side = 0.1;
  const Model m = load_model(path, o);
  EXPECT_NEAR((m.stats.bbox_max - m.stats.bbox_min).maxCoeff(), 0.1, 1e-12);
  EXPECT_NEAR(m.scale, 0.05, 1e-12);
}

TEST(LoadModel, FlippedFaceIsRepairedAndReported) {
  std::string text = kCubeOff;
  text.replace(text.find("4 4 5 6 7"), 9, "4 7 6 5 4");
  const Model m = load_model(test::write_file("flip.off", text));
  EXPECT_EQ(m.repairs.flipped_faces, 2);
  EXPECT_TRUE(m.stats.closed);
  EXPECT_NEAR(*m.stats.volume, 8.0, 1e-12);
}

TEST(LoadModel, StrictRefusesARepeatedVertexOthersDropIt) {
  std::string text = kCubeOff;
  text.replace(text.find("8 6 0"), 5, "8 7 0");
  text += "3 0 0 1\n";
  const std::string path = test::write_file("rep.off", text);
  EXPECT_EQ(load_model(path).repairs.degenerate_faces, 1);
  LoadOptions strict;
  strict.strict = true;
  try {
    load_model(path, strict);
    FAIL() << "strict mode accepted a repeated vertex";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("face 6 lists vertex 0 twice"));
  }
}

TEST(LoadModel, NothingLeftAfterRepairIsAnError) {
  const std::string path =
      test::write_file("one.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n");
  try {
    load_model(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no valid triangles"));
    EXPECT_EQ(e.file(), path);
  }
}

TEST(LoadModel, PartsMergedOrKept) {
  // a unit cube split into two open objects: an open box and its lid, each with own vertices
  std::string obj;
  const std::vector<std::vector<std::array<int, 4>>> objects = {
      {{0, 2, 3, 1}, {0, 1, 5, 4}, {2, 6, 7, 3}, {1, 3, 7, 5}, {0, 4, 6, 2}}, {{4, 5, 7, 6}}};
  int base = 1;
  for (size_t o = 0; o < objects.size(); ++o) {
    obj += "o part" + std::to_string(o) + "\n";
    for (int v = 0; v < 8; ++v) {
      obj += "v " + std::to_string(v & 1) + " " + std::to_string((v >> 1) & 1) + " " +
             std::to_string((v >> 2) & 1) + "\n";
    }
    for (const auto& q : objects[o]) {
      obj += "f " + std::to_string(base + q[0]) + " " + std::to_string(base + q[1]) + " " +
             std::to_string(base + q[2]) + " " + std::to_string(base + q[3]) + "\n";
    }
    base += 8;
  }
  const std::string path = test::write_file("split.obj", obj);

  // kept apart: two open parts, never welded together
  LoadOptions keep;
  keep.parts = PartMode::kKeep;
  const Model kept = load_model(path, keep);
  EXPECT_EQ(kept.stats.parts, 2);
  EXPECT_EQ(kept.mesh.part_names.size(), 2u);
  EXPECT_EQ(kept.stats.components, 2);
  EXPECT_FALSE(kept.stats.closed);
  EXPECT_EQ(kept.mesh.face_part.back(), 1);

  // merged: the lid welds onto the box's rim and the cube is closed
  const Model merged = load_model(path);
  EXPECT_EQ(merged.mesh.part_names.size(), 1u);
  EXPECT_EQ(merged.stats.vertices, 8);
  EXPECT_EQ(merged.stats.components, 1);
  EXPECT_TRUE(merged.stats.closed);
  EXPECT_NEAR(*merged.stats.volume, 1.0, 1e-12);
}

TEST(LoadModel, OrganizedCloudBecomesAMesh) {
  std::string pcd =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 3\n"
      "POINTS 9\nDATA ascii\n";
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      pcd += std::to_string(0.01 * c) + " " + std::to_string(0.01 * r) + " 1\n";
    }
  }
  const Model m = load_model(test::write_file("grid.pcd", pcd));
  EXPECT_TRUE(m.from_cloud);
  EXPECT_EQ(m.stats.triangles, 8);
  EXPECT_NEAR(m.stats.area, 0.02 * 0.02, 1e-9);
  EXPECT_FALSE(m.stats.closed);
  LoadOptions tight;
  tight.grid.max_edge = 0.005;
  EXPECT_THROW(load_model(test::write_file("grid.pcd", pcd), tight), InputError);
}

TEST(LoadModel, UnorganizedCloudIsAClearError) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  try {
    load_model(test::write_file("pts.ply", ply));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unorganized point cloud of 3 points"));
  }
}

TEST(LoadModel, GeneratedSpecsAndTheirErrors) {
  const Model m = load_model("gen:cube:side=0.5");
  EXPECT_NEAR(*m.stats.volume, 0.125, 1e-12);
  EXPECT_THAT([] { load_model("gen:sphere"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("unknown generated model 'sphere'")));
  EXPECT_THAT([] { load_model("gen:cube:edge=1"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("'edge=1' is not key=value")));
  EXPECT_THAT([] { load_model("gen:cube:side=abc"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("value of side")));
}

TEST(LoadModel, MissingFileAndEmptyFolder) {
  EXPECT_THAT([] { load_model("/nonexistent/x.off"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("no such file")));
  test::write_file("notes.txt", "not a model");
  EXPECT_THAT([] { load_model(test::temp_dir().string()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("a folder with no model files")));
}

TEST(LoadModel, AFolderIsOneSceneOfItsModelFiles) {
  // two cubes apart, a text file that is skipped; parts named after their files
  test::write_file("a.off", kCubeOff);
  const std::string b = R"(OFF
8 6 0
3 0 0
4 0 0
4 1 0
3 1 0
3 0 1
4 0 1
4 1 1
3 1 1
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 2 3 7 6
4 1 2 6 5
4 3 0 4 7
)";
  test::write_file("b.off", b);
  test::write_file("_stats.txt", "skipped");
  LoadOptions keep;
  keep.parts = PartMode::kKeep;
  const Model m = load_model(test::temp_dir().string(), keep);
  EXPECT_EQ(m.format, "folder of 2 files");
  EXPECT_EQ(m.stats.parts, 2);
  EXPECT_EQ(m.stats.triangles, 24);
  EXPECT_EQ(m.mesh.file_faces, 12);
  ASSERT_EQ(m.mesh.part_names.size(), 2u);
  EXPECT_EQ(m.mesh.part_names[0], "a.off");
  EXPECT_EQ(m.mesh.part_names[1], "b.off");
  EXPECT_NEAR(*m.stats.volume, 8.0 + 1.0, 1e-12);
  // a bad file in the folder is named
  test::write_file("c.off", "OFF\n8 6 0\n1 2\n");
  EXPECT_THAT([] { load_model(test::temp_dir().string()); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("c.off")));
}

}  // namespace
}  // namespace plinth
