// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/read_off.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/error.h"

namespace plinth {
namespace {

using ::testing::HasSubstr;

constexpr char kSquareOff[] = R"(OFF
# a unit square as one quad, with a colour after the face
4 1 0
0 0 0
1 0 0
1 1 0
0 1 0
4 0 1 2 3 255 0 0
)";

TEST(ReadOff, ReadsPolygonsAndSkipsComments) {
  const Soup s = read_off(kSquareOff, "square.off");
  ASSERT_EQ(s.parts.size(), 1u);
  EXPECT_EQ(s.parts[0].V.rows(), 4);
  ASSERT_EQ(s.parts[0].num_faces(), 1u);
  EXPECT_EQ(s.parts[0].poly_indices, (std::vector<int32_t>{0, 1, 2, 3}));
  EXPECT_FALSE(s.is_cloud);
}

TEST(ReadOff, CountsOnTheHeaderLineAndColourVariant) {
  const Soup s =
      read_off("COFF 3 1 0\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n", "c.off");
  EXPECT_EQ(s.parts[0].V.rows(), 3);
  EXPECT_EQ(s.parts[0].V(1, 0), 1.0);
}

// the message of the InputError that reading `text` throws
std::string error_of(const std::string& text) {
  try {
    read_off(text, "bad.off");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.off");
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(ReadOff, BadInputNamesTheProblemAndTheLine) {
  EXPECT_THAT(error_of(""), HasSubstr("no content"));
  EXPECT_THAT(error_of("PLY\n3 1 0\n"), HasSubstr("not an OFF file"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n"), HasSubstr("declares 3 vertices"));
  EXPECT_THAT(error_of("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
              HasSubstr("declares 2 faces"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"),
              HasSubstr("line 4: vertex x is not finite"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n"), HasSubstr("not finite"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
              HasSubstr("line 6: face 0 refers to vertex 7, but there are 3 vertices"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
              HasSubstr("refers to vertex -1"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
              HasSubstr("a face needs at least 3"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"),
              HasSubstr("expected vertex y, found 'x'"));
  EXPECT_THAT(error_of("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"),
              HasSubstr("unexpected content"));
  EXPECT_THAT(error_of("OFF\n-3 1 0\n"), HasSubstr("vertex count"));
  EXPECT_THAT(error_of("4OFF\n"), HasSubstr("not supported"));
}

TEST(ReadOff, LyingHeaderIsRefusedBeforeAllocating) {
  // two billion vertices in a 30-byte file
  EXPECT_THAT(error_of("OFF\n2000000000 1 0\n0 0 0\n"), HasSubstr("more than the"));
}

}  // namespace
}  // namespace plinth
