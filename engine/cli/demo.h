// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>

namespace plinth {

/// The `plinth demo` showcase: load, repair, summarise and cluster every generated model and, when
/// the shared datasets folder is there, a few real ones of each kind, as a table on `out`; place
/// objects on the paper's analytic cases; then a small sweep (generated objects, and real ones
/// when the folder is there) on a table, a shelf and a plate with a hole into a store in `dir`
/// (made afresh), its report, and a heatmap, ending with the paths to open. Returns the process
/// exit code (0 when every model loaded as expected and every file was written).
int run_demo(const std::optional<std::filesystem::path>& datasets, const std::filesystem::path& dir,
             std::ostream& out);

}  // namespace plinth
