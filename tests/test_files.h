// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers for tests that need files: a temporary folder per test, the shared datasets.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace plinth::test {

/// A fresh folder for the running test, emptied on first use.
inline std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "plinth_tests" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  static std::string last;
  if (last != dir.string()) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    last = dir.string();
  }
  return dir;
}

/// Write `content` to `name` in the test's folder; returns the path.
inline std::string write_file(const std::string& name, const std::string& content) {
  const std::filesystem::path p = temp_dir() / name;
  std::ofstream(p, std::ios::binary) << content;
  return p.string();
}

}  // namespace plinth::test
