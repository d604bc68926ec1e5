// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/reach_map_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/error.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;

// the UR5 with a coarse map, quick to build
ReachMapSource ur5() {
  ReachMapSource s{std::string(PLINTH_ROBOTS) + "/ur5.urdf", "base_link", "tool0", {}};
  s.options.voxel = 0.1;
  s.options.direction_cells = 2;
  return s;
}

// the error's text of running f, or "" when it throws nothing
template <typename F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReachMapFile, AWrittenMapReadsBackBitForBit) {
  const ReachMapSource source = ur5();
  CacheResult result;
  const ReachMap built = cached_reach_map(source, {}, result);
  EXPECT_EQ(result, CacheResult::kNone);
  const fs::path path = test::temp_dir() / "ur5.prm";
  write_reach_map(path, built, source);
  ReachMapOptions options;
  const ReachMap read = read_reach_map(path, &source, &options);
  EXPECT_TRUE(read.bits == built.bits);
  EXPECT_EQ(read.cells, built.cells);
  EXPECT_EQ(read.voxel, built.voxel);
  EXPECT_TRUE(read.origin == built.origin);
  EXPECT_EQ(read.key_offset, built.key_offset);
  EXPECT_EQ(read.samples, built.samples);
  EXPECT_EQ(options.direction_cells, 2);
  EXPECT_GT(read.reached_bins(), 0u);
}

TEST(ReachMapFile, AMapOfAnotherRobotOrDamagedIsAnErrorNamingTheFile) {
  const ReachMapSource source = ur5();
  CacheResult result;
  const fs::path path = test::temp_dir() / "ur5.prm";
  write_reach_map(path, cached_reach_map(source, {}, result), source);
  // another tool link
  ReachMapSource other = source;
  other.tool_link = "link_6";
  EXPECT_NE(input_error([&] { read_reach_map(path, &other); }).find("built for another URDF"),
            std::string::npos);
  // a byte changed
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x5a');
  }
  const std::string damaged = input_error([&] { read_reach_map(path, &source); });
  EXPECT_NE(damaged.find(path.string()), std::string::npos);
  EXPECT_NE(damaged.find("damaged"), std::string::npos);
  // missing
  EXPECT_NE(input_error([&] { read_reach_map(test::temp_dir() / "none.prm"); }).find("cannot open"),
            std::string::npos);
  // a URDF that is not there
  ReachMapSource missing = source;
  missing.urdf = (test::temp_dir() / "none.urdf").string();
  EXPECT_NE(input_error([&] { reach_map_key(missing); }).find("none.urdf"), std::string::npos);
}

TEST(ReachMapFile, TheCacheBuildsOnceAndReplacesADamagedEntry) {
  const ReachMapSource source = ur5();
  const fs::path dir = test::temp_dir() / "cache";
  CacheResult result;
  const ReachMap first = cached_reach_map(source, dir, result);
  EXPECT_EQ(result, CacheResult::kStored);
  const ReachMap second = cached_reach_map(source, dir, result);
  EXPECT_EQ(result, CacheResult::kHit);
  EXPECT_TRUE(second.bits == first.bits);
  // other options: another entry
  ReachMapSource finer = source;
  finer.options.direction_cells = 3;
  cached_reach_map(finer, dir, result);
  EXPECT_EQ(result, CacheResult::kStored);
  // a truncated entry is rebuilt
  for (const auto& e : fs::directory_iterator(dir)) {
    fs::resize_file(e.path(), 64);
  }
  const ReachMap again = cached_reach_map(source, dir, result);
  EXPECT_EQ(result, CacheResult::kReplaced);
  EXPECT_TRUE(again.bits == first.bits);
}

}  // namespace
}  // namespace plinth
