// SPDX-License-Identifier: GPL-3.0-or-later
// Heatmaps: a grid of clicks over an environment seen from above (or over one supporting level
// of it), each cell placed through the batch engine, with the best placement's margin (or its
// number of feasible poses) and the test that rejected the cell where nothing holds.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/placement.h"
#include "engine/sweep.h"

namespace plinth {

/// A view of an environment from above: two axes across gravity, and a cut against it above
/// which nothing is seen (a level's view cuts just under the level above it).
struct TopView {
  Eigen::Vector3d e1_W = Eigen::Vector3d::UnitX();  ///< the view's x axis, across gravity
  Eigen::Vector3d e2_W = Eigen::Vector3d::UnitY();  ///< its y axis (up x e1)
  Eigen::Vector3d up_W = Eigen::Vector3d::UnitZ();  ///< against gravity
  Eigen::Vector2d lo = Eigen::Vector2d::Zero();     ///< the extent's corner, metres along e1, e2
  Eigen::Vector2d hi = Eigen::Vector2d::Zero();     ///< the opposite corner
  double cut = 0;                                   ///< rays start at this height along up
  /// A level's view: the surfaces below this height are not the level's (-infinity: none).
  double floor = -std::numeric_limits<double>::infinity();
  std::optional<double> level;  ///< the level's height, for a level's view
};

/// The surface a view sees at (u, v): the first face facing up (faces seen from behind are
/// passed through, as a board's underside when the cut runs inside it) along the ray down from
/// the cut, and that face. face -1 when there is none.
struct ViewHit {
  int32_t face = -1;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< the face's unit normal
};
ViewHit view_hit(const PlacementModel& env, const TopView& view, double u, double v);

/// The heights (along -gravity) of the environment's supporting levels: its contact clusters
/// that face up within max_slope and hold at least min_area, those within 2 cm of each other
/// as one (the largest one's height), lowest first.
std::vector<double> supporting_levels(const PlacementModel& env, const Eigen::Vector3d& gravity_W,
                                      double max_slope, double min_area);

/// The view of `env` from above (gravity_W down), over its whole extent; with `level`, the view
/// of the supporting level nearest that height (within 3 cm; std::invalid_argument listing the
/// levels otherwise): cut 1 mm under the next level up, the surfaces more than 2 cm below the
/// level left out.
TopView top_view(const PlacementModel& env, const Eigen::Vector3d& gravity_W,
                 std::optional<double> level = std::nullopt);

/// What a heatmap cell holds.
enum class HeatmapValue {
  kMargin,  ///< the best placement's stability margin, metres
  kPoses,   ///< the number of feasible poses at the cell (contact and yaw; every candidate tested)
};

/// "margin" or "yaws" (what the CLI's --value takes).
const char* heatmap_value_name(HeatmapValue v);

/// Why a cell holds no placement, or that it holds one (kNone). A cell's test is the last one
/// that any of its candidates reached: where none passes, it is the one that stopped the
/// candidates that got furthest (the convexity test, Theorem 1, counts as inclusion).
enum class CellVerdict { kNone, kInclusion, kStability, kReach, kCollision, kNoSurface };
inline constexpr int kCellVerdicts = 6;

/// "none", "inclusion", "stability", "reach", "collision" or "no_surface".
const char* cell_verdict_name(CellVerdict v);

/// The verdict of a sweep's job: kNone when it found a placement, else the last test that any
/// of its candidates reached (as a heatmap cell's).
CellVerdict job_verdict(const JobRow& row);

/// How to make a heatmap.
struct HeatmapOptions {
  double resolution = 0.02;     ///< a cell's side, metres
  std::optional<double> level;  ///< a supporting level's height: its view (top_view)
  /// When set: only this part of the view (corners along its axes e1, e2, metres).
  std::optional<Eigen::AlignedBox2d> region;
  HeatmapValue value = HeatmapValue::kMargin;
  /// The search's options (for the cells, click_only is set and clearance unset; `all` with
  /// kPoses).
  PlacementOptions place;
  std::filesystem::path cache_dir;  ///< clusters; empty: none
  /// The store the cells run into (kept, so a rerun resumes); empty: a temporary one.
  std::filesystem::path db;
  int64_t max_cells = 4'000'000;  ///< a finer grid is an error
  int batch = 256;                ///< cells per committed transaction
};

/// A heatmap: `width` by `height` cells of side `resolution`, row i and column j covering
/// view.lo + (j, i) * resolution to view.lo + (j + 1, i + 1) * resolution, row by row from lo.
struct Heatmap {
  TopView view;
  double resolution = 0;
  int width = 0, height = 0;
  HeatmapValue value_kind = HeatmapValue::kMargin;
  std::vector<double> value;                    ///< #cells: NaN where no placement holds
  std::vector<CellVerdict> verdict;             ///< #cells
  std::vector<Eigen::Vector3d> p_W;             ///< #cells: the clicked surface point (NaN: none)
  std::array<int64_t, kCellVerdicts> counts{};  ///< cells per verdict
  std::vector<double> levels;                   ///< the environment's supporting levels
  std::string object, env;                      ///< their sources
  double time_s = 0;
  /// Stopped by the caller's flag before every cell was placed: the cells are not filled in
  /// (the store, when options.db names one, keeps the `committed` cells placed for a rerun).
  bool stopped = false;
  int64_t committed = 0;
};

/// The heatmap of `object` on `env` (both prepared): the cells' surface points found by
/// view_hit at their centres, each placed (click_only) through run_sweep into the store, and
/// read back. `progress` and `stop` as run_sweep's (stopped: Heatmap::stopped, no cell filled
/// in). Throws InputError naming the object when it has no contact candidate,
/// std::invalid_argument for a bad resolution, level or grid size.
Heatmap compute_heatmap(std::shared_ptr<const PlacementModel> object,
                        std::shared_ptr<const PlacementModel> env, const HeatmapOptions& options,
                        const std::function<void(const SweepProgress&)>& progress = {},
                        const std::atomic<bool>* stop = nullptr);

/// {"resolution", "origin": [x, y], "width", "height", "values": [[number or null, ...], ...],
/// "rejected_by": [[name, ...], ...], "value", "counts": {name: n}, "level", "levels", "cut",
/// "axes": {"x": [...], "y": [...]}, "object", "env", "time_s"}, rows from the origin (lo).
nlohmann::json heatmap_json(const Heatmap& map);

}  // namespace plinth
