// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/model.h"

namespace plinth {

/// A model's measurements and repairs as JSON (the `plinth info --json` format).
nlohmann::json model_json(const Model& model);

/// The same as a few aligned lines of text for a terminal.
std::string model_text(const Model& model);

/// The repairs as one comma-separated phrase ("none" when nothing was done).
std::string repairs_text(const RepairReport& repairs);

}  // namespace plinth
