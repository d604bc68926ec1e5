// SPDX-License-Identifier: GPL-3.0-or-later
// Every real model in the shared datasets loads, or fails with a clear InputError; the counts of
// what loads and what is closed are pinned. Skipped, saying so, where the folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "engine/datasets_path.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/model.h"
#include "engine/read_pcd.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;

struct Tally {
  int files = 0;
  int loaded = 0;
  int closed = 0;
  int64_t triangles = 0;
  std::vector<std::string> errors;
};

// load every model file under `folder` (recursively), counting what loads and closes
Tally load_all(const std::string& folder, const LoadOptions& options = {}) {
  Tally t;
  const auto root = shared_datasets();
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(*root / folder)) {
    const std::string ext = entry.path().extension().string();
    if (entry.is_regular_file() &&
        (ext == ".off" || ext == ".ply" || ext == ".obj" || ext == ".stl" || ext == ".pcd")) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    ++t.files;
    try {
      const Model m = load_model(p.string(), options);
      ++t.loaded;
      t.closed += m.stats.closed ? 1 : 0;
      t.triangles += m.stats.triangles;
      EXPECT_GT(m.stats.area, 0.0) << p;
    } catch (const InputError& e) {
      // a clear error names the file
      EXPECT_EQ(e.file(), p.string());
      t.errors.push_back(e.what());
    }
  }
  return t;
}

#define REQUIRE_SHARED_DATASETS()                                                           \
  if (!shared_datasets()) {                                                                 \
    GTEST_SKIP() << "shared datasets folder not found (set PLINTH_DATASETS or place it at " \
                    "../shared/datasets)";                                                  \
  }

TEST(SharedDatasets, AllTwentyYcbScansLoadClosed) {
  REQUIRE_SHARED_DATASETS();
  const Tally t = load_all("ycb");
  EXPECT_EQ(t.files, 20);
  EXPECT_EQ(t.loaded, 20);
  EXPECT_EQ(t.closed, 20);
}

TEST(SharedDatasets, AllPsbModelsLoad) {
  REQUIRE_SHARED_DATASETS();
  LoadOptions o;
  o.longest_side = 0.3;
  const Tally t = load_all("psb", o);
  EXPECT_EQ(t.files, 200);
  EXPECT_EQ(t.loaded, 200);
  // raw web models: 39 are closed as files; after repair table9 closes too, and shelves1 (one
  // stray double-sided triangle, kept single) does not
  EXPECT_EQ(t.closed, 40);
}

TEST(SharedDatasets, ObjectsAndScenesLoad) {
  REQUIRE_SHARED_DATASETS();
  const Tally objects = load_all("objects");
  EXPECT_EQ(objects.files, 5);
  EXPECT_EQ(objects.loaded, 5);
  const Tally scenes = load_all("scenes");
  EXPECT_EQ(scenes.files, 205);
  EXPECT_EQ(scenes.loaded, 205);
  for (const std::string& e : scenes.errors) {
    ADD_FAILURE() << e;
  }
}

TEST(SharedDatasets, CloudsBecomeLargeMeshesWithNoTriangleAcrossAJump) {
  REQUIRE_SHARED_DATASETS();
  int clouds = 0;
  for (const auto& entry : fs::directory_iterator(*shared_datasets() / "clouds")) {
    if (entry.path().extension() != ".pcd") {
      continue;
    }
    ++clouds;
    SCOPED_TRACE(entry.path().string());
    const LoadOptions o;
    const Soup soup = read_pcd(read_file_bytes(entry.path().string()), entry.path().string());
    const Model m = build_model(soup, entry.path().string(), o);
    EXPECT_EQ(m.cloud_points, 640 * 480);
    EXPECT_GT(m.cloud_invalid_points, 0);
    EXPECT_GT(m.stats.triangles, 300000);
    // recompute the thresholds on every triangle plinth kept
    int64_t bad = 0;
    for (Eigen::Index f = 0; f < m.mesh.F.rows(); ++f) {
      const Eigen::Vector3d a = m.mesh.V.row(m.mesh.F(f, 0)), b = m.mesh.V.row(m.mesh.F(f, 1)),
                            c = m.mesh.V.row(m.mesh.F(f, 2));
      bad += grid_triangle_ok(a, b, c, soup.p_sensor, o.grid) ? 0 : 1;
    }
    EXPECT_EQ(bad, 0);
    EXPECT_TRUE(m.mesh.V.allFinite());
  }
  EXPECT_EQ(clouds, 4);
}

}  // namespace
}  // namespace plinth
