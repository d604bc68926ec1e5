// SPDX-License-Identifier: GPL-3.0-or-later
// Analytic models that tests, benchmarks and demos use as ground truth: metres, z up, each
// sitting on z = 0 and (unless said) centred on the z axis.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "kernels/mesh_types.h"

namespace plinth::gen {

/// A generated triangle mesh, closed and wound outward unless its description says otherwise.
struct GeneratedModel {
  std::string name;
  MatX3d V;  ///< #V by 3, metres
  MatX3i F;  ///< #F by 3
};

/// One kind of generated model and its parameters with their defaults (metres, degrees, counts).
struct GeneratorInfo {
  std::string name;
  std::string description;
  std::map<std::string, double> defaults;
};

/// Every generator plinth has, by name.
const std::vector<GeneratorInfo>& generators();

/// Build a model from a spec `NAME` or `NAME:key=value,key=value` (keys from its defaults).
/// Throws std::invalid_argument naming the unknown model, the unknown key or the bad value.
GeneratedModel generate(const std::string& spec);

}  // namespace plinth::gen
