// SPDX-License-Identifier: GPL-3.0-or-later
// datasets/fetch_psb.sh on a local archive of the official layout (no network in tests).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "engine/psb_classes.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// run a shell command; its exit code and both streams
std::pair<int, std::string> shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  for (size_t n; (n = fread(buf.data(), 1, buf.size(), pipe)) > 0;) {
    out.append(buf.data(), n);
  }
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, out};
}

TEST(FetchPsb, UnpacksAnArchiveOfTheOfficialLayoutOnceAndRefusesADamagedOne) {
  const fs::path dir = test::temp_dir();
  // an archive as the PSB's: psb_v1/benchmark/db/N/mN/mN.off and the classification files
  const fs::path src = dir / "src" / "psb_v1" / "benchmark";
  fs::create_directories(src / "db" / "0" / "m3");
  fs::create_directories(src / "db" / "1" / "m101");
  fs::create_directories(src / "classification" / "v1" / "base");
  std::ofstream(src / "db" / "0" / "m3" / "m3.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::ofstream(src / "db" / "1" / "m101" / "m101.off")
      << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  std::ofstream(src / "classification" / "v1" / "base" / "train.cla")
      << "PSB 1\n1 2\n\nvase 0 2\n3\n101\n";
  const std::string zip = (dir / "psb_v1.zip").string();
  ASSERT_EQ(shell("cd " + (dir / "src").string() + " && zip -qr " + zip + " psb_v1").first, 0);
  const std::string script = std::string(PLINTH_DATASETS_SOURCE) + "/fetch_psb.sh";
  // unpacked: the layout, the classes, the count
  const fs::path dest = dir / "psb";
  const auto [code, out] = shell("sh " + script + " " + dest.string() + " --zip " + zip);
  ASSERT_EQ(code, 0) << out;
  EXPECT_THAT(out, HasSubstr("2 models"));
  EXPECT_THAT(out, HasSubstr("1,814"));
  EXPECT_TRUE(fs::exists(dest / "benchmark" / "db" / "1" / "m101" / "m101.off"));
  EXPECT_FALSE(fs::exists(dest / ".unpacking"));
  EXPECT_EQ(psb_class((dest / "benchmark" / "db" / "1" / "m101" / "m101.off").string()), "vase");
  // a second run leaves it
  const auto again = shell("sh " + script + " " + dest.string() + " --zip " + zip);
  EXPECT_EQ(again.first, 0);
  EXPECT_THAT(again.second, HasSubstr("already unpacked"));
  // a damaged archive, an archive of something else, no archive, no arguments
  {
    std::ofstream damaged(dir / "damaged.zip", std::ios::binary);
    damaged << "PK\x03\x04 not really a zip";
  }
  const auto damaged = shell("sh " + script + " " + (dir / "d1").string() + " --zip " +
                             (dir / "damaged.zip").string());
  EXPECT_EQ(damaged.first, 1);
  EXPECT_THAT(damaged.second, HasSubstr("damaged.zip"));
  ASSERT_EQ(shell("cd " + (dir / "src").string() + " && zip -qr " + (dir / "other.zip").string() +
                  " psb_v1/benchmark/db")
                .first,
            0);
  const auto other = shell("sh " + script + " " + (dir / "d2").string() + " --zip " +
                           (dir / "other.zip").string());
  EXPECT_EQ(other.first, 1);
  EXPECT_THAT(other.second, HasSubstr("no benchmark/db and benchmark/classification"));
  EXPECT_FALSE(fs::exists(dir / "d2" / ".unpacking"));
  EXPECT_EQ(shell("sh " + script + " " + (dir / "d3").string() + " --zip none.zip").first, 2);
  EXPECT_EQ(shell("sh " + script).first, 2);
}

}  // namespace
}  // namespace plinth
