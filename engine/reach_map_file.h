// SPDX-License-Identifier: GPL-3.0-or-later
// Reachability maps on disk: a robot's map is built once and kept, keyed by its URDF's bytes,
// the chain's links and the map's options, in the cache folder or in a file of the user's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/cache_entry.h"
#include "kernels/reach_map.h"

namespace plinth {

/// Bump when build_reach_map can give another map for the same robot and options.
inline constexpr uint32_t kReachMapVersion = 1;

/// The cache's entries of reachability maps (`<key>.prm`).
inline constexpr CacheEntryKind kReachMapEntry = {
    {'P', 'L', 'N', 'T', 'R', 'M', 'P', '1'}, kReachMapVersion, "prm"};

/// What a map is built for: a URDF, the chain's links, the map's options.
struct ReachMapSource {
  std::string urdf;  ///< the URDF file's path
  std::string base_link, tool_link;
  ReachMapOptions options;
};

/// The key of a map: a 64-bit hash of the URDF file's bytes, the link names, the options and
/// kReachMapVersion. Throws InputError naming the URDF when it cannot be read.
uint64_t reach_map_key(const ReachMapSource& source);

/// Write `map` (built for `source`) to `path` as a checked entry, through a temporary and a
/// rename; an InputError naming `path` when it cannot be written.
void write_reach_map(const std::filesystem::path& path, const ReachMap& map,
                     const ReachMapSource& source);

/// The map in `path`, checked: an InputError naming `path` when it is missing, damaged, not a
/// map, or (with `source`) built for another URDF or links than source's. The options it was
/// built with go to `options` when given (source->options is not used).
ReachMap read_reach_map(const std::filesystem::path& path, const ReachMapSource* source = nullptr,
                        ReachMapOptions* options = nullptr);

/// The map of `source`'s arm, from the cache folder `dir` when there and intact (`<key>.prm`),
/// else built and stored there; `dir` empty: built, not stored. Throws InputError for a bad URDF.
ReachMap cached_reach_map(const ReachMapSource& source, const std::filesystem::path& dir,
                          CacheResult& result);

}  // namespace plinth
