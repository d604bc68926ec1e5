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

/// The file name's extension in lower case, with its dot ("" when there is none).
std::string lower_extension(const std::string& path);

/// Write `bytes` to `path` through a temporary beside it and a rename, so that a reader never
/// sees a half-written file; an InputError naming `path` when it cannot be written.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace plinth
