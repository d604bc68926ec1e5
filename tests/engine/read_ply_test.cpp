// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_ply.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/error.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

constexpr char kAsciiTriangle[] = R"(ply
format ascii 1.0
comment a triangle with normals and a quality element after it
element vertex 3
property float x
property float y
property float nx
property float z
element face 1
property list uchar int vertex_indices
element quality 1
property list uchar float values
end_header
0 0 9 0
1 0 9 0
0 1 9 2
3 0 1 2
2 0.5 0.25
)";

TEST(ReadPly, AsciiWithExtraPropertiesAndElements) {
  const Soup s = read_ply(kAsciiTriangle, "t.ply");
  ASSERT_EQ(s.parts[0].V.rows(), 3);
  EXPECT_EQ(s.parts[0].V(2, 2), 2.0);  // z comes after nx
  EXPECT_EQ(s.parts[0].poly_indices, (std::vector<int32_t>{0, 1, 2}));
}

// a binary PLY of one triangle: float32 x y z, uchar count + int32 indices
std::string binary_triangle(bool big_endian, int bad_index = -1) {
  std::string out = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    std::string bytes(static_cast<const char*>(p), n);
    if (big_endian) {
      std::reverse(bytes.begin(), bytes.end());
    }
    out += bytes;
  };
  const float v[9] = {0, 0, 0, 2, 0, 0, 0, 3, 0};
  for (float f : v) {
    put(&f, 4);
  }
  const unsigned char n = 3;
  out += static_cast<char>(n);
  for (int32_t i : {0, 1, bad_index >= 0 ? bad_index : 2}) {
    put(&i, 4);
  }
  return out;
}

TEST(ReadPly, BinaryBothByteOrders) {
  for (bool big : {false, true}) {
    const Soup s = read_ply(binary_triangle(big), "b.ply");
    EXPECT_EQ(s.parts[0].V(1, 0), 2.0f) << (big ? "big" : "little");
    EXPECT_EQ(s.parts[0].V(2, 1), 3.0f);
    EXPECT_EQ(s.parts[0].poly_indices, (std::vector<int32_t>{0, 1, 2}));
  }
}

std::string error_of(const std::string& bytes) {
  try {
    read_ply(bytes, "bad.ply");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(ReadPly, BadInputNamesTheProblem) {
  EXPECT_THAT(error_of("plx\n"), HasSubstr("not a PLY file"));
  EXPECT_THAT(error_of("ply\nformat ascii 1.0\nelement vertex 1\n"), HasSubstr("end_header"));
  EXPECT_THAT(error_of("ply\nformat foo 1.0\nend_header\n"), HasSubstr("unknown PLY format"));
  EXPECT_THAT(
      error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"),
      HasSubstr("x, y and z"));
  EXPECT_THAT(error_of(binary_triangle(false, 9)), HasSubstr("refers to vertex 9"));
  const std::string whole = binary_triangle(false);
  EXPECT_THAT(error_of(whole.substr(0, whole.size() - 5)), HasSubstr("truncated"));
  const std::string ascii = kAsciiTriangle;
  EXPECT_THAT(error_of(ascii.substr(0, ascii.find("3 0 1 2"))), HasSubstr("truncated"));
  std::string nan_vertex = kAsciiTriangle;
  nan_vertex.replace(nan_vertex.find("1 0 9 0"), 7, "nan 0 9 0");
  EXPECT_THAT(error_of(nan_vertex), HasSubstr("vertex 1 has a non-finite coordinate"));
}

TEST(ReadPly, PointsWithGridInfoAreAnOrganizedCloud) {
  const Soup s = read_ply(
      "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 2\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n"
      "0 0 1\n1 0 1\nnan nan nan\n1 1 1\n",
      "cloud.ply");
  EXPECT_TRUE(s.is_cloud);
  EXPECT_EQ(s.cloud_width, 2);
  EXPECT_EQ(s.cloud_height, 2);
  EXPECT_TRUE(std::isnan(s.parts[0].V(2, 0)));
}

}  // namespace
}  // namespace plinth
