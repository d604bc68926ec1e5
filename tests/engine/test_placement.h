// SPDX-License-Identifier: GPL-3.0-or-later
// A model loaded, clustered and prepared for placement queries, for the placement tests.
#pragma once

#include <memory>
#include <string>

#include "engine/placement.h"

namespace plinth::test {

inline std::unique_ptr<PlacementModel> prepare(const std::string& source) {
  return load_placement_model(source);
}

}  // namespace plinth::test
