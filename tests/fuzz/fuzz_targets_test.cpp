// SPDX-License-Identifier: GPL-3.0-or-later
// Every input the fuzzers found a fault with (tests/fuzz/regressions/<target>/) and every seed
// kind, replayed through the same target bodies in the plain build.
#include "tests/fuzz/fuzz_targets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace plinth::fuzz {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(FuzzTargets, EveryRegressionInputIsAnsweredCleanly) {
  const fs::path root = PLINTH_FUZZ_REGRESSIONS;
  int replayed = 0;
  for (const Target& target : targets()) {
    const fs::path dir = root / target.name;
    if (!fs::is_directory(dir)) {
      continue;
    }
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      const Violation v = target.run(bytes_of(e.path()));
      EXPECT_FALSE(v) << target.name << " " << e.path() << ": " << v.value_or("");
      ++replayed;
    }
  }
  // every folder under regressions/ is a target's
  for (const fs::directory_entry& e : fs::directory_iterator(root)) {
    bool known = false;
    for (const Target& target : targets()) {
      known = known || e.path().filename() == target.name;
    }
    EXPECT_TRUE(known) << e.path() << " is not a fuzz target's folder";
  }
  EXPECT_GT(replayed, 0);
}

}  // namespace
}  // namespace plinth::fuzz
