// SPDX-License-Identifier: GPL-3.0-or-later
// A model loaded, clustered and prepared for placement queries, for the placement tests.
#pragma once

#include <memory>
#include <string>

#include "engine/placement.h"

namespace plinth::test {

inline std::unique_ptr<PlacementModel> prepare(const std::string& source) {
  Model m = load_model(source);
  ClusteredModel c = cluster_model(m.mesh);
  return std::make_unique<PlacementModel>(std::move(m), std::move(c));
}

}  // namespace plinth::test
