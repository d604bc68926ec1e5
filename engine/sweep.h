// SPDX-License-Identifier: GPL-3.0-or-later
// Batch sweeps: every object placed at every click of every environment, on the TBB pool in
// batches, each batch committed to the result store, so a killed sweep resumes where it stopped
// and one bad model fails only its own jobs.
#pragma once

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "engine/click_sets.h"
#include "engine/model.h"
#include "engine/placement.h"
#include "engine/result_store.h"

namespace plinth {

/// A model of a sweep and what is particular to it.
struct SweepModel {
  /// A file, a folder (as one scene of parts) or a gen: model; for a composed scene, its name.
  std::string source;
  /// When not empty: the model is the scene composed of these parts (load_scene).
  std::vector<ScenePart> parts;
  LoadOptions load;
  /// Objects: points on the object (frame O) whose clusters are its only contact candidates
  /// (empty: the sweep's, PlacementOptions::contact_points_O).
  std::vector<Eigen::Vector3d> contact_points_O;
  /// Objects: the tool's pose in O while the robot holds it (unset: the robot's grasp).
  std::optional<Eigen::Isometry3d> X_OT;
  /// Environments: its own clicks (unset: the sweep's).
  std::optional<ClickSet> clicks;
  /// When set: the model already loaded, clustered and prepared from the above (the sweep uses
  /// it as it is, as a heatmap does with the environment it renders).
  std::shared_ptr<const PlacementModel> prepared;
};

/// How a sweep model loads again, as JSON: its source, load options, scene parts, contacts,
/// grasp and own clicks (a store keeps it for its report).
nlohmann::json sweep_model_json(const SweepModel& model);

/// The sweep model that sweep_model_json described; throws std::invalid_argument naming what is
/// malformed.
SweepModel sweep_model_from_json(const nlohmann::json& j);

/// A sweep model loaded, clustered (cached in cache_dir when given) and prepared: `prepared` when
/// set, else its scene of parts or its source. Throws as load_placement_model does.
std::shared_ptr<const PlacementModel> load_sweep_model(const SweepModel& model,
                                                       const std::filesystem::path& cache_dir);

/// The sweep models of `sources`, each with the load options `load`.
std::vector<SweepModel> sweep_models(const std::vector<std::string>& sources,
                                     const LoadOptions& load = {});

/// What a sweep runs.
struct SweepSpec {
  std::vector<SweepModel> objects, envs;
  ClickSet clicks;
  PlacementOptions place;
  std::filesystem::path cache_dir;  ///< clusters; empty: none
  int batch = 64;                   ///< jobs per committed transaction
  /// Run only shard `shard` of `shards` (0-based): the jobs whose number leaves that remainder
  /// (a store per shard; plinth merge joins them).
  int shard = 0, shards = 1;
};

/// Where a sweep is, for progress reports.
struct SweepProgress {
  int64_t done = 0;     ///< jobs in the store
  int64_t total = 0;    ///< jobs of the sweep
  int64_t skipped = 0;  ///< of done: committed by an earlier run
  double elapsed_s = 0;
};

/// What a sweep did.
struct SweepSummary {
  int64_t sweep_jobs = 0;                                         ///< of the whole sweep
  int64_t jobs = 0, skipped = 0, ran = 0, failed = 0, found = 0;  ///< of this shard
  int64_t models = 0, failed_models = 0;
  double time_s = 0;
  bool stopped = false;  ///< asked to stop before every job ran (what ran is committed); when
                         ///< asked while the models loaded, no job is counted (jobs is 0)
};

/// The expansion of sweep paths: a folder of objects becomes its model files (recursively,
/// sorted: the PSB's db/N/mN/mN.off layout or a flat folder); a glob (`*`, `?`, `[`) its sorted
/// matches; anything else stays as it is (a file, a gen: model, or a folder meant as one scene
/// when `folders_are_scenes`). Throws InputError naming a glob that matches nothing.
std::vector<std::string> expand_model_paths(const std::vector<std::string>& paths,
                                            bool folders_are_scenes);

/// Run `spec` into `store`: models loaded and clustered once each (in parallel; a model that
/// fails is a models row with its error, and each of its jobs a row with it), the jobs (for each
/// environment, each of its clicks, each object) numbered in that order, those the store lacks
/// run on the TBB pool, their rows committed `batch` at a time as they finish. The rows do not
/// depend on the thread count (times aside). `progress` is called after each commit, one call
/// at a time. The store's sweep table also keeps the description "spec": each model's
/// sweep_model_json under "objects" and "envs", the click set's text, gravity and the search's
/// switches.
///
/// With `stop`: once it reads true (set from a signal handler, say), no job starts; the jobs
/// running finish and every finished row is committed before run_sweep returns, `stopped` set.
SweepSummary run_sweep(const SweepSpec& spec, ResultStore& store,
                       const std::function<void(const SweepProgress&)>& progress = {},
                       const std::atomic<bool>* stop = nullptr);

}  // namespace plinth
