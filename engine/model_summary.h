// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/clusters.h"
#include "engine/model.h"

namespace plinth {

/// A model's measurements and repairs as JSON (the `plinth info --json` format).
nlohmann::json model_json(const Model& model);

/// The same as a few aligned lines of text for a terminal.
std::string model_text(const Model& model);

/// A model's clusters as JSON (the `plinth cluster --json` format): per cluster its id, area,
/// outward normal, CoG, convexity, table_leg, parts, triangles, neighbours and holes, and
/// face_cluster: the cluster of each face of the file in file order, -1 where repair dropped it.
nlohmann::json clusters_json(const Model& model, const ClusteredModel& clusters);

/// A short text summary of a model's clusters: counts by convexity, table legs, the largest.
std::string clusters_text(const Model& model, const ClusteredModel& clusters);

/// The repairs as one comma-separated phrase ("none" when nothing was done).
std::string repairs_text(const RepairReport& repairs);

}  // namespace plinth
