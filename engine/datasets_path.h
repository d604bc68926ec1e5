// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <filesystem>
#include <optional>

namespace plinth {

/// The folder of shared real datasets: $PLINTH_DATASETS when set, else the build's default
/// (`../shared/datasets` beside the source tree). Empty when that folder does not exist.
std::optional<std::filesystem::path> shared_datasets();

}  // namespace plinth
