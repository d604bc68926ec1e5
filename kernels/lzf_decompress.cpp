// SPDX-License-Identifier: GPL-3.0-or-later
#include "kernels/lzf_decompress.h"

namespace plinth {

int64_t lzf_decompress(std::span<const uint8_t> in, std::span<uint8_t> out) {
  size_t ip = 0;
  size_t op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      // literal run of ctrl + 1 bytes
      const size_t len = ctrl + 1;
      if (ip + len > in.size() || op + len > out.size()) {
        return -1;
      }
      for (size_t k = 0; k < len; ++k) {
        out[op++] = in[ip++];
      }
      continue;
    }

    // back reference: length, then offset behind the write position
    size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in.size()) {
        return -1;
      }
      len += in[ip++];
    }
    len += 2;
    if (ip >= in.size()) {
      return -1;
    }
    const size_t back = ((ctrl & 0x1fu) << 8) + in[ip++] + 1;
    if (back > op || op + len > out.size()) {
      return -1;
    }
    // byte by byte: source and destination may overlap (runs)
    for (size_t k = 0; k < len; ++k, ++op) {
      out[op] = out[op - back];
    }
  }
  return static_cast<int64_t>(op);
}

}  // namespace plinth
