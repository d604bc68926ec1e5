// SPDX-License-Identifier: GPL-3.0-or-later
// The planner checked by physics over many queries (`plinth validate`): clicks sampled on the
// environments' upward surfaces, each object placed there, each reported placement dropped in
// Bullet (engine/physics_referee); the precision is stable in physics / judged.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/physics_referee.h"
#include "engine/placement.h"

namespace plinth {

/// Clicks on a surface: n points on faces whose outward normal is within max_slope of up
/// (against gravity_W), chosen with probability proportional to face area, from a fixed seed
/// (the same clicks on every machine). With `keep`, a point it refuses is drawn again, up to
/// 100 n draws in all. Fewer than n (none) when no face faces up, or when keep refuses too many.
std::vector<Eigen::Vector3d> sample_clicks(
    const Mesh& mesh, int n, const Eigen::Vector3d& gravity_W, double max_slope, uint64_t seed,
    const std::function<bool(const Eigen::Vector3d&)>& keep = nullptr);

/// What a validation run does.
struct ValidationOptions {
  int clicks_per_env = 10;
  uint64_t seed = 1;
  double max_slope = 30.0 * 3.14159265358979323846 / 180.0;  ///< of a clicked face, radians
  /// Referee every reported placement of a query; otherwise only the best (the planner's answer).
  bool every_placement = false;
  PlacementOptions place;  ///< gravity_W also sets the referee's gravity
  RefereeOptions referee;
  ConvexDecompositionOptions pieces;
  std::filesystem::path cache_dir;  ///< clusters and pieces; empty: none
};

/// One refereed placement.
struct ValidationTrial {
  int32_t object = 0, env = 0;  ///< indices into the run's lists
  Eigen::Vector3d click = Eigen::Vector3d::Zero();
  int32_t rank = 0;  ///< the placement's rank in its query's answer
  Placement placement;
  RefereeVerdict verdict;
};

/// The outcome of a validation run.
struct ValidationReport {
  std::vector<ValidationTrial> trials;  ///< by object, environment, click, rank
  int64_t queries = 0;
  int64_t empty_queries = 0;  ///< queries with no placement
  int64_t judged = 0, stayed = 0;
  double time_s = 0;
  /// stayed / judged; NaN when nothing was judged.
  double precision() const;
};

/// Place every object at options.clicks_per_env sampled clicks of every environment and referee
/// the answers (queries run in parallel on the TBB pool; the report does not depend on the
/// thread count).
ValidationReport validate(const std::vector<const PlacementModel*>& objects,
                          const std::vector<const PlacementModel*>& envs,
                          const ValidationOptions& options);

/// A validation run as JSON: objects and envs (their sources), queries, empty_queries, judged,
/// stayed, precision (null when nothing was judged), time_s, and each trial (object, env, click,
/// rank, placement as in `plinth place --json`, and physics: judged, stays, moved, turned_deg).
nlohmann::json validation_json(const std::vector<const PlacementModel*>& objects,
                               const std::vector<const PlacementModel*>& envs,
                               const ValidationReport& report);

/// The run for a terminal: the counts and precision overall and per environment, and the first
/// max_failures placements that did not stay.
std::string validation_text(const std::vector<const PlacementModel*>& objects,
                            const std::vector<const PlacementModel*>& envs,
                            const ValidationReport& report, int max_failures = 20);

}  // namespace plinth
