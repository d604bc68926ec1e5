// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace plinth {

/// Decode an LZF stream (the compression of PCD's binary_compressed data) into `out`.
///
/// The stream is a sequence of runs: a control byte below 32 copies that many plus one literal
/// bytes; any other control byte is a back reference of length (ctrl >> 5) + 2 (with one more
/// length byte when ctrl >> 5 is 7) to an offset given by its low 5 bits and the next byte.
/// Every read and write is bounds-checked.
///
/// Returns the number of bytes written, or -1 when the stream is malformed or would overflow
/// `out`.
int64_t lzf_decompress(std::span<const uint8_t> in, std::span<uint8_t> out);

}  // namespace plinth
