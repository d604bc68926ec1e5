// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/datasets_path.h"

#include <cstdlib>

namespace plinth {

std::optional<std::filesystem::path> shared_datasets() {
  const char* env = std::getenv("PLINTH_DATASETS");
  const std::filesystem::path root = env && *env ? env : PLINTH_DATASETS_DEFAULT;
  std::error_code ec;
  if (std::filesystem::is_directory(root, ec)) {
    return std::filesystem::weakly_canonical(root, ec);
  }
  return std::nullopt;
}

}  // namespace plinth
