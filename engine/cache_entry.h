// SPDX-License-Identifier: GPL-3.0-or-later
// One checked file of the on-disk cache: a magic, a version, the key it answers, a payload and
// a checksum, written through a temporary and a rename so a crash never leaves half an entry.
// The clusters, the convex pieces and the reachability maps are entries of their own kinds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace plinth {

/// 64-bit FNV-1a, the hash of cache keys and entry checksums.
struct Fnv {
  uint64_t h = 1469598103934665603ull;
  void add(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h = (h ^ p[i]) * 1099511628211ull;
    }
  }
  template <typename T>
  void add(const T& v) {
    add(&v, sizeof v);
  }
};

/// What a cache lookup did.
enum class CacheResult {
  kNone,      ///< no cache in use, or it could not be written (the result is still right)
  kHit,       ///< read from the cache
  kStored,    ///< computed and stored
  kReplaced,  ///< a stale or corrupt entry was found, recomputed and replaced
};

/// "none", "hit", "stored" or "replaced".
const char* cache_result_name(CacheResult r);

/// A kind of entry: an 8-byte magic, the version of what computed it, the file extension.
struct CacheEntryKind {
  char magic[8];
  uint32_t version;
  const char* extension;
};

/// `dir`/<key as 16 hex digits>.<extension>.
std::filesystem::path cache_entry_path(const std::filesystem::path& dir, const CacheEntryKind& kind,
                                       uint64_t key);

/// The payload of the entry at `path` when it is intact, of this kind and version and answers
/// `key` (any key when `key` is nullopt, and then `key_out` gets the stored one); nullopt when
/// the file is absent (`corrupt` false) or unusable (`corrupt` true).
std::optional<std::string> read_cache_entry(const std::filesystem::path& path,
                                            const CacheEntryKind& kind, std::optional<uint64_t> key,
                                            bool& corrupt, uint64_t* key_out = nullptr);

/// Write an entry through a temporary of this process's own and a rename (parent folders
/// created); false when that fails, leaving no file behind.
bool write_cache_entry(const std::filesystem::path& path, const CacheEntryKind& kind, uint64_t key,
                       std::string_view payload);

/// The value under `key` of `kind` in the cache folder `dir`: parse(payload) of an intact entry
/// (a std::optional, empty when the payload does not add up), else compute(), stored as
/// serialize(value). A damaged entry is replaced; a folder that cannot be written only turns the
/// cache off. `dir` empty: compute() alone. `result` says which happened.
template <typename Parse, typename Compute, typename Serialize>
auto cached_entry(const CacheEntryKind& kind, uint64_t key, const std::filesystem::path& dir,
                  CacheResult& result, Parse&& parse, Compute&& compute, Serialize&& serialize)
    -> decltype(compute()) {
  result = CacheResult::kNone;
  if (dir.empty()) {
    return compute();
  }
  // an intact entry answers; a damaged one is replaced
  const std::filesystem::path path = cache_entry_path(dir, kind, key);
  bool corrupt = false;
  if (const std::optional<std::string> payload = read_cache_entry(path, kind, key, corrupt)) {
    if (auto cached = parse(*payload)) {
      result = CacheResult::kHit;
      return std::move(*cached);
    }
    corrupt = true;
  }
  auto value = compute();
  if (write_cache_entry(path, kind, key, serialize(value))) {
    result = corrupt ? CacheResult::kReplaced : CacheResult::kStored;
  }
  return value;
}

}  // namespace plinth
