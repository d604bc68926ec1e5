// SPDX-License-Identifier: GPL-3.0-or-later
// The benchmark model list (bench/models.bench), loaded once per process.
#pragma once

#include <string>
#include <vector>

#include "engine/model.h"

namespace plinth::bench {

/// One benchmark input: its name, where it came from, and the loaded model.
struct BenchModel {
  std::string name;
  std::string source;              ///< as listed
  std::vector<std::string> files;  ///< the files read (a folder lists several)
  Model model;
};

/// Every model of bench/models.bench that can be had here (missing shared data is skipped).
const std::vector<BenchModel>& bench_models();

}  // namespace plinth::bench
