// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cache_entry.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>

namespace plinth {
namespace {

// the entry's layout: this header, the payload, the checksum of everything before it
struct Header {
  char magic[8];
  uint32_t version;
  uint32_t reserved;
  uint64_t key;
  uint64_t payload;
};

}  // namespace

const char* cache_result_name(CacheResult r) {
  switch (r) {
    case CacheResult::kNone:
      return "none";
    case CacheResult::kHit:
      return "hit";
    case CacheResult::kStored:
      return "stored";
    case CacheResult::kReplaced:
      return "replaced";
  }
  return "none";
}

std::filesystem::path cache_entry_path(const std::filesystem::path& dir, const CacheEntryKind& kind,
                                       uint64_t key) {
  char name[40];
  std::snprintf(name, sizeof name, "%016llx.%s", static_cast<unsigned long long>(key),
                kind.extension);
  return dir / name;
}

std::optional<std::string> read_cache_entry(const std::filesystem::path& path,
                                            const CacheEntryKind& kind, std::optional<uint64_t> key,
                                            bool& corrupt, uint64_t* key_out) {
  corrupt = false;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return std::nullopt;
  }
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  // the header: this kind, this version, this key, and a size that adds up
  corrupt = true;
  Header h;
  if (bytes.size() < sizeof h + 8) {
    return std::nullopt;
  }
  std::memcpy(&h, bytes.data(), sizeof h);
  if (std::memcmp(h.magic, kind.magic, 8) != 0 || h.version != kind.version ||
      (key && h.key != *key) || h.payload != bytes.size() - sizeof h - 8) {
    return std::nullopt;
  }
  // the checksum
  Fnv sum;
  sum.add(bytes.data(), bytes.size() - 8);
  uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - 8, 8);
  if (stored != sum.h) {
    return std::nullopt;
  }
  corrupt = false;
  if (key_out) {
    *key_out = h.key;
  }
  return bytes.substr(sizeof h, size_t(h.payload));
}

bool write_cache_entry(const std::filesystem::path& path, const CacheEntryKind& kind, uint64_t key,
                       std::string_view payload) {
  Header h{};
  std::memcpy(h.magic, kind.magic, 8);
  h.version = kind.version;
  h.key = key;
  h.payload = payload.size();
  std::string bytes(reinterpret_cast<const char*>(&h), sizeof h);
  bytes.append(payload);
  Fnv sum;
  sum.add(bytes.data(), bytes.size());
  bytes.append(reinterpret_cast<const char*>(&sum.h), 8);

  std::error_code ec;
  if (path.has_parent_path()) {
    std::filesystem::create_directories(path.parent_path(), ec);
  }
  // a temporary of this process's own: concurrent writers of one key never mix their bytes
  const std::filesystem::path tmp = path.string() + "." + std::to_string(::getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return false;
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace plinth
