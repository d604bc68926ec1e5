// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <string>

namespace plinth {

/// Largest model file plinth reads, bytes (4 GiB); larger files are refused before reading.
inline constexpr int64_t kMaxModelFileBytes = int64_t{4} << 30;

/// Check that `path` is a readable, non-empty regular file within kMaxModelFileBytes, or throw
/// an InputError naming it. Returns its size in bytes.
int64_t check_model_file(const std::string& path);

/// The whole content of `path`, or an InputError naming it: missing, a folder, unreadable,
/// empty, or larger than kMaxModelFileBytes.
std::string read_file_bytes(const std::string& path);

}  // namespace plinth
