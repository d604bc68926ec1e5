// SPDX-License-Identifier: GPL-3.0-or-later
// The fuzz targets' bodies: one input through one of plinth's readers by its real entry point.
// The libFuzzer binaries (tests/fuzz/fuzz_main.cpp) and the regression test
// (tests/fuzz/fuzz_targets_test.cpp) both call these, so a finding replays in the plain build.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plinth::fuzz {

/// What an input broke: empty when the reader answered it properly (a result whose invariants
/// hold, or an InputError naming the file); else the rule it broke. Crashes, hangs and leaks are
/// the sanitizers' and libFuzzer's to find.
using Violation = std::optional<std::string>;

/// A model file through load_model, then clustered when small: the first byte picks the
/// extension (OFF, PLY, OBJ, STL by its value modulo 4), the rest is the file.
Violation load_model_input(std::string_view bytes);

/// A PCD point cloud through load_model (read_pcd, then the grid triangulation).
Violation read_pcd_input(std::string_view bytes);

/// A sweep spec (YAML) through parse_sweep_spec, relative paths against datasets/sweeps.
Violation sweep_spec_input(std::string_view bytes);

/// A cache entry for a small fixed mesh through cluster_model's cache: an even first byte wraps
/// the rest as an intact entry's payload (so the payload parser is reached past the checksum),
/// an odd one writes the rest as the entry file itself; then every consumer of the clusters runs.
Violation cache_entry_input(std::string_view bytes);

/// A target by name ("load_model", "read_pcd", "sweep_spec", "cache_entry").
struct Target {
  const char* name;
  Violation (*run)(std::string_view bytes);
};

/// Every target.
const std::vector<Target>& targets();

}  // namespace plinth::fuzz
