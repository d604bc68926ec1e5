// SPDX-License-Identifier: GPL-3.0-or-later
// The clicks a sweep asks about on each environment: a grid over its upward surfaces, or points
// sampled on them, or points given.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/placement.h"

namespace plinth {

/// How a sweep picks clicks on an environment.
struct ClickSet {
  enum class Kind { kGrid, kRandom, kPoints };
  Kind kind = Kind::kRandom;
  double spacing = 0.1;                 ///< grid: metres between grid lines, across gravity
  int count = 16;                       ///< random: clicks per environment
  uint64_t seed = 1;                    ///< random
  std::vector<Eigen::Vector3d> points;  ///< points: the same clicks on every environment
  double max_slope = 30.0 * 3.14159265358979323846 / 180.0;  ///< of a clicked face, radians
  /// grid: only over this box of W (the grid laid over its part of the environment, clicks
  /// outside it dropped); unset: the whole environment.
  std::optional<Eigen::AlignedBox3d> region;
};

/// "grid:SPACING", "random:N[:SEED]" or "X,Y,Z[;X,Y,Z...]"; throws std::invalid_argument
/// naming what is wrong.
ClickSet parse_click_set(const std::string& text);

/// A text naming every setting of `set` (its fingerprint in a store; parse_click_set reads
/// back the part before the first space).
std::string click_set_text(const ClickSet& set);

/// `set` as JSON: {"kind": "grid"|"random"|"points", "spacing", "count", "seed", "points",
/// "max_slope" (radians), "region": [[x, y, z], [x, y, z]] or null}.
nlohmann::json click_set_json(const ClickSet& set);

/// The click set click_set_json described; throws std::invalid_argument when malformed.
ClickSet click_set_from_json(const nlohmann::json& j);

/// The frame a view from above and a grid of clicks share: up against gravity, e1 and e2 across
/// it (e1 along x unless up is nearly x, then along y; e2 = up x e1).
struct GravityFrame {
  Eigen::Vector3d e1, e2, up;
};
GravityFrame gravity_frame(const Eigen::Vector3d& gravity_W);

/// The clicks of `set` on `env`, in a fixed order. grid: the grid lines of `spacing` across the
/// environment's box seen along gravity (clipped to the region; cells centred on the box), each
/// line's ray down through the whole box, a click on every face it crosses that faces up within
/// max_slope with at least 1 cm free above it (every level of a shelf, not a leg's top under its
/// board); random: sample_clicks with the seed mixed with env_index, keeping the points with
/// the same room above (1 mm above them is outside every closed part, and nothing lies within
/// 1 cm above), so that no click lands on a face hidden under another part.
std::vector<Eigen::Vector3d> clicks_for(const PlacementModel& env, const ClickSet& set,
                                        const Eigen::Vector3d& gravity_W, int env_index);

}  // namespace plinth
