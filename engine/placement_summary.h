// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "engine/placement.h"

namespace plinth {

/// One placement as JSON: position and quaternion [x, y, z, w] of X_WO, clusters, kind,
/// contact, hull_facet, margin, clearance, click_distance, at_click, yaw_deg; reach (true, or
/// null without a robot), joints and preplace_joints (radians or metres; empty without one).
nlohmann::json placement_json(const Placement& placement);

/// A placement query's answer as JSON (the `plinth place --json` format): placements (position
/// and quaternion [x, y, z, w] of X_WO, clusters, kind, contact ("cluster" or "hull_facet"),
/// hull_facet, margin, clearance,
/// click_distance, at_click, yaw_deg), rejected counts per test, candidates, evaluated, rays, the
/// click's surface point and cluster, the clusters tried, the CoG used, note and time_s.
nlohmann::json placement_json(const PlacementModel& object, const PlacementModel& env,
                              const PlacementResult& result);

/// A few lines of text for a terminal: the best placements and the rejection counts.
std::string placement_text(const PlacementModel& object, const PlacementModel& env,
                           const PlacementResult& result);

}  // namespace plinth
