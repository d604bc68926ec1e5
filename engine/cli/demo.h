// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>

namespace plinth {

/// The `plinth demo` showcase: load, repair, summarise and cluster every generated model and, when
/// the shared datasets folder is there, a few real ones of each kind, as a table on `out`. Returns
/// the process exit code (0 when every model loaded as expected).
int run_demo(const std::optional<std::filesystem::path>& datasets, std::ostream& out);

}  // namespace plinth
