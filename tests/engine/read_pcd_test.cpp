// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_pcd.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/error.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

std::string header(const std::string& data, int w, int h, int points = -1) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
         "WIDTH " +
         std::to_string(w) + "\nHEIGHT " + std::to_string(h) +
         "\nVIEWPOINT 0.5 0 0 1 0 0 0\nPOINTS " + std::to_string(points < 0 ? w * h : points) +
         "\nDATA " + data + "\n";
}

// point i of a 2 x 2 grid: (i, 10 i, 1), the third one missing
float coord(int i, int axis) {
  if (i == 2) {
    return NAN;
  }
  return axis == 0 ? float(i) : axis == 1 ? 10.0f * i : 1.0f;
}

void expect_grid(const Soup& s) {
  EXPECT_TRUE(s.is_cloud);
  EXPECT_EQ(s.cloud_width, 2);
  EXPECT_EQ(s.cloud_height, 2);
  EXPECT_EQ(s.p_sensor.x(), 0.5);
  ASSERT_EQ(s.parts[0].V.rows(), 4);
  EXPECT_EQ(s.parts[0].V(3, 1), 30.0);
  EXPECT_TRUE(std::isnan(s.parts[0].V(2, 0)));
}

TEST(ReadPcd, Ascii) {
  expect_grid(
      read_pcd(header("ascii", 2, 2) + "0 0 1 7\n1 10 1 7\nnan nan nan 7\n3 30 1 7\n", "a.pcd"));
}

TEST(ReadPcd, Binary) {
  std::string body;
  for (int i = 0; i < 4; ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      const float v = coord(i, axis);
      body.append(reinterpret_cast<const char*>(&v), 4);
    }
    body.append(4, '\x7');
  }
  expect_grid(read_pcd(header("binary", 2, 2) + body, "b.pcd"));
}

// binary_compressed: fields one after the other, LZF-coded as plain literal runs
std::string compressed_body(uint32_t claim_uncompressed = 0) {
  std::string raw;
  for (int axis = 0; axis < 4; ++axis) {
    for (int i = 0; i < 4; ++i) {
      const float v = axis < 3 ? coord(i, axis) : 0.0f;
      raw.append(reinterpret_cast<const char*>(&v), 4);
    }
  }
  std::string lzf;
  for (size_t at = 0; at < raw.size(); at += 32) {
    const size_t n = std::min<size_t>(32, raw.size() - at);
    lzf += static_cast<char>(n - 1);
    lzf += raw.substr(at, n);
  }
  const uint32_t sizes[2] = {uint32_t(lzf.size()),
                             claim_uncompressed ? claim_uncompressed : uint32_t(raw.size())};
  return std::string(reinterpret_cast<const char*>(sizes), 8) + lzf;
}

TEST(ReadPcd, BinaryCompressed) {
  expect_grid(read_pcd(header("binary_compressed", 2, 2) + compressed_body(), "c.pcd"));
}

std::string error_of(const std::string& bytes) {
  try {
    read_pcd(bytes, "bad.pcd");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(ReadPcd, HeaderThatLiesIsRefused) {
  EXPECT_THAT(error_of(header("ascii", 2, 2, 5) + "0 0 0 0\n"), HasSubstr("POINTS 5"));
  EXPECT_THAT(error_of(header("binary", 1000, 1000) + std::string(64, '\0')),
              HasSubstr("binary data holds 64 bytes"));
  EXPECT_THAT(error_of(header("binary_compressed", 2, 2) + compressed_body(4096)),
              HasSubstr("unpacks to 4096 bytes"));
  std::string cut = header("binary_compressed", 2, 2) + compressed_body();
  EXPECT_THAT(error_of(cut.substr(0, cut.size() - 10)), HasSubstr("truncated"));
  std::string corrupt = header("binary_compressed", 2, 2) + compressed_body();
  corrupt[header("binary_compressed", 2, 2).size() + 8] = char(0xE0);  // a bogus back reference
  EXPECT_THAT(error_of(corrupt), HasSubstr("corrupt"));
}

TEST(ReadPcd, OtherBadInput) {
  EXPECT_THAT(error_of("\n\n"), HasSubstr("no content"));
  EXPECT_THAT(error_of("ply\nformat ascii\n"), HasSubstr("not a PCD file"));
  EXPECT_THAT(error_of("VERSION 0.7\nFIELDS x y z\nSIZE 4 4\n"), HasSubstr("SIZE lists 2 entries"));
  EXPECT_THAT(error_of("VERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
                       "DATA ascii\n1 2\n"),
              HasSubstr("no x, y and z"));
  EXPECT_THAT(error_of("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                       "WIDTH 1\nHEIGHT 1\n"),
              HasSubstr("without a DATA line"));
  EXPECT_THAT(error_of(header("ascii", 2, 2) + "0 0 1 7\n1 10 1 7\n"), HasSubstr("truncated"));
}

}  // namespace
}  // namespace plinth
