// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/reach_map_file.h"

#include <cstring>

#include "engine/cache_entry.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/robot.h"

namespace plinth {
namespace {

// fixed-size values appended to, and read back from, a payload
struct Writer {
  std::string bytes;
  template <typename T>
  void put(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
};
struct Reader {
  const std::string& bytes;
  size_t at = 0;
  template <typename T>
  bool get(T& v) {
    if (bytes.size() - at < sizeof v) {
      return false;
    }
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
    return true;
  }
};

// the options as the key and the file hold them
void put_options(Writer& w, const ReachMapOptions& o) {
  w.put(o.voxel);
  w.put(int32_t(o.direction_cells));
  w.put(int32_t(o.rolls));
  w.put(o.missing);
  w.put(o.max_samples);
}
bool get_options(Reader& r, ReachMapOptions& o) {
  int32_t directions = 0, rolls = 0;
  const bool ok = r.get(o.voxel) && r.get(directions) && r.get(rolls) && r.get(o.missing) &&
                  r.get(o.max_samples);
  o.direction_cells = directions;
  o.rolls = rolls;
  return ok;
}

std::string payload_of(const ReachMap& map, const ReachMapOptions& options) {
  Writer w;
  put_options(w, options);
  w.put(map.voxel);
  w.put(int32_t(map.cells));
  w.put(map.origin.x());
  w.put(map.origin.y());
  w.put(map.origin.z());
  w.put(int32_t(map.direction_cells));
  w.put(int32_t(map.rolls));
  w.put(map.key_offset);
  w.put(map.samples);
  w.put(int32_t(map.rounds));
  w.put(map.missing);
  w.put(uint64_t(map.bits.size()));
  w.bytes.append(reinterpret_cast<const char*>(map.bits.data()), map.bits.size() * 8);
  return std::move(w.bytes);
}

// the map and its options from a payload; nullopt when it does not add up
std::optional<ReachMap> map_of(const std::string& payload, ReachMapOptions& options) {
  Reader r{payload};
  ReachMap map;
  int32_t cells = 0, directions = 0, rolls = 0, rounds = 0;
  uint64_t words = 0;
  if (!get_options(r, options) || !r.get(map.voxel) || !r.get(cells) || !r.get(map.origin.x()) ||
      !r.get(map.origin.y()) || !r.get(map.origin.z()) || !r.get(directions) || !r.get(rolls) ||
      !r.get(map.key_offset) || !r.get(map.samples) || !r.get(rounds) || !r.get(map.missing) ||
      !r.get(words)) {
    return std::nullopt;
  }
  map.cells = cells;
  map.direction_cells = directions;
  map.rolls = rolls;
  map.rounds = rounds;
  if (!(map.voxel > 0) || cells < 1 || cells > 1 << 16 || directions < 1 || directions > 64 ||
      rolls < 1 || rolls > 360 || words != (map.bins() + 63) / 64 ||
      payload.size() - r.at != words * 8) {
    return std::nullopt;
  }
  map.bits.resize(size_t(words));
  std::memcpy(map.bits.data(), payload.data() + r.at, size_t(words) * 8);
  return map;
}

}  // namespace

uint64_t reach_map_key(const ReachMapSource& source) {
  Fnv f;
  f.add(kReachMapVersion);
  const std::string urdf = read_file_bytes(source.urdf);
  f.add(uint64_t(urdf.size()));
  f.add(urdf.data(), urdf.size());
  for (const std::string* name : {&source.base_link, &source.tool_link}) {
    f.add(uint64_t(name->size()));
    f.add(name->data(), name->size());
  }
  Writer w;
  put_options(w, source.options);
  f.add(w.bytes.data(), w.bytes.size());
  return f.h;
}

void write_reach_map(const std::filesystem::path& path, const ReachMap& map,
                     const ReachMapSource& source) {
  if (!write_cache_entry(path, kReachMapEntry, reach_map_key(source),
                         payload_of(map, source.options))) {
    throw InputError(path.string(), "cannot write the reachability map there");
  }
}

ReachMap read_reach_map(const std::filesystem::path& path, const ReachMapSource* source,
                        ReachMapOptions* options) {
  // an intact map file
  bool corrupt = false;
  uint64_t key = 0;
  const std::optional<std::string> payload =
      read_cache_entry(path, kReachMapEntry, std::nullopt, corrupt, &key);
  if (!payload) {
    throw InputError(path.string(), corrupt ? "not a reachability map of this plinth version, or "
                                              "damaged (rebuild it with plinth reach-map)"
                                            : "cannot open the reachability map");
  }
  ReachMapOptions stored;
  std::optional<ReachMap> map = map_of(*payload, stored);
  if (!map) {
    throw InputError(path.string(),
                     "a damaged reachability map (rebuild it with plinth reach-map)");
  }
  // built for this robot
  if (source) {
    ReachMapSource built_for = *source;
    built_for.options = stored;
    if (reach_map_key(built_for) != key) {
      throw InputError(path.string(),
                       "the reachability map was built for another URDF or links "
                       "than " +
                           source->urdf + " from " + source->base_link + " to " +
                           source->tool_link);
    }
  }
  if (options) {
    *options = stored;
  }
  return std::move(*map);
}

ReachMap cached_reach_map(const ReachMapSource& source, const std::filesystem::path& dir,
                          CacheResult& result) {
  return cached_entry(
      kReachMapEntry, reach_map_key(source), dir, result,
      [](const std::string& payload) {
        ReachMapOptions stored;
        return map_of(payload, stored);
      },
      [&] {
        return build_reach_map(read_arm_chain(source.urdf, source.base_link, source.tool_link),
                               source.options);
      },
      [&](const ReachMap& map) { return payload_of(map, source.options); });
}

}  // namespace plinth
