// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/lzf_decompress.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace plinth {
namespace {

std::string decode(const std::vector<uint8_t>& in, size_t capacity, int64_t& n) {
  std::vector<uint8_t> out(capacity);
  n = lzf_decompress(in, out);
  return n < 0 ? std::string() : std::string(out.begin(), out.begin() + n);
}

TEST(LzfDecompress, LiteralRun) {
  int64_t n = 0;
  EXPECT_EQ(decode({2, 'a', 'b', 'c'}, 16, n), "abc");
  EXPECT_EQ(n, 3);
}

TEST(LzfDecompress, BackReferenceMayOverlapItsOutput) {
  // "ab", then copy 6 bytes from 2 back: "abababab"
  int64_t n = 0;
  const uint8_t ctrl = uint8_t((4 << 5) | 0);  // length 4 + 2, offset high bits 0
  EXPECT_EQ(decode({1, 'a', 'b', ctrl, 1}, 16, n), "abababab");
}

TEST(LzfDecompress, LongBackReferenceUsesALengthByte) {
  // "x", then 7 + 3 + 2 = 12 copies of it
  int64_t n = 0;
  const uint8_t ctrl = uint8_t(7 << 5);
  EXPECT_EQ(decode({0, 'x', ctrl, 3, 0}, 32, n), std::string(13, 'x'));
}

TEST(LzfDecompress, MalformedStreamsAreRefused) {
  int64_t n = 0;
  decode({1, 'a'}, 16, n);  // literal run cut short
  EXPECT_EQ(n, -1);
  decode({0, 'a', uint8_t(1 << 5), 5}, 16, n);  // reference before the start
  EXPECT_EQ(n, -1);
  decode({0, 'a', uint8_t(1 << 5)}, 16, n);  // reference missing its offset byte
  EXPECT_EQ(n, -1);
  decode({3, 'a', 'b', 'c', 'd'}, 3, n);  // more output than room
  EXPECT_EQ(n, -1);
}

}  // namespace
}  // namespace plinth
