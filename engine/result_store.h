// SPDX-License-Identifier: GPL-3.0-or-later
// A sweep's results in SQLite (WAL, one transaction per batch): one row per job and one per
// model. A store killed at any moment keeps every committed batch, so a rerun resumes.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "engine/placement.h"

struct sqlite3;

namespace plinth {

/// A model of the sweep, as loaded.
struct ModelRow {
  int32_t id = 0;
  std::string role;  ///< "object" or "env"
  std::string source;
  std::string model_class;  ///< the benchmark class (psb_class; "" when none)
  int64_t triangles = 0;
  int64_t clusters = 0;
  double load_s = 0;     ///< reading, repair and measurement
  double cluster_s = 0;  ///< clustering (0 when the cache answered)
  std::string cache;     ///< where the clusters came from: none, hit, stored, replaced
  std::string repairs;   ///< the repair counts as JSON
  std::string error;     ///< why it could not be loaded ("" when it was)
};

/// One job: an object placed at a click on an environment.
struct JobRow {
  int64_t id = 0;
  int32_t object = 0, env = 0;
  int32_t click = -1;  ///< index among the environment's clicks (-1: it has none)
  Eigen::Vector3d p_WClick = Eigen::Vector3d::Zero();
  int64_t placements = 0;  ///< feasible placements found (the first in rank order, or all)
  bool has_best = false;
  Placement best;
  std::array<int64_t, kPlacementTests> rejected{};
  int64_t candidates = 0, evaluated = 0;
  double time_s = 0;  ///< the query's wall time
  std::string error;  ///< why the job failed ("" when it ran)
};

/// The store of one sweep.
class ResultStore {
 public:
  /// Open (or create) the store at `path` in WAL mode. Throws InputError naming the file when it
  /// cannot be opened or is not a plinth store.
  explicit ResultStore(const std::filesystem::path& path);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  /// Tie the store to one sweep (or one shard of it, "K/N"; "" for the whole): the first call
  /// records `fingerprint`, the sweep's job count and the shard; later ones (a resume) throw
  /// InputError naming the file when the store holds another sweep or another shard.
  void bind(const std::string& fingerprint, int64_t jobs, const std::string& shard = "");
  /// Which of jobs 0 .. jobs-1 are committed.
  std::vector<bool> done(int64_t jobs) const;
  /// Record the models (replacing earlier rows of the same role and id), in one transaction.
  void put_models(const std::vector<ModelRow>& models);
  /// Record a batch of jobs in one transaction; a job already there is left as it was.
  void put_jobs(const std::vector<JobRow>& jobs);
  /// Number of job rows.
  int64_t job_count() const;
  /// Every job row, by id, as put_jobs took them (a stored NULL reads as NaN; the joints of a
  /// reached placement are not kept).
  std::vector<JobRow> jobs() const;
  /// Every model row: the objects', then the environments', each by id.
  std::vector<ModelRow> models() const;
  /// Record a value of the sweep table beside the ones bind keeps (a description of the sweep,
  /// such as how its models load again), replacing an earlier one of the key.
  void put_value(const std::string& key, const std::string& text);
  /// A value of the sweep table ("fingerprint", "jobs", "shard"); "" when absent.
  std::string value(const std::string& key) const;
  /// Copy every row of the store at `in` that this one lacks (models: replaced; the sweep
  /// table's descriptions: kept where this one has them), in one transaction; the caller checks
  /// that both hold the same sweep.
  void merge_from(const std::filesystem::path& in);
  const std::filesystem::path& path() const { return path_; }

 private:
  void exec(const std::string& sql) const;
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

/// Delete the store at `path` and its WAL files (a fresh store for a sweep run again from
/// nothing); a store that is not there is no error.
void remove_store(const std::filesystem::path& path);

/// Join the stores `inputs` (shards of one sweep) into the store at `output` (created, or one
/// of the same sweep): every job and model row once. Throws InputError naming the first store
/// of another sweep. Returns the sweep's job count and the rows the output then holds.
struct MergeSummary {
  int64_t jobs = 0, rows = 0;
};
MergeSummary merge_stores(const std::filesystem::path& output,
                          const std::vector<std::filesystem::path>& inputs);

/// Write a table of the store at `path` (`jobs` or `models`) to `out`, ordered by id (models:
/// the objects', then the environments'), as CSV
/// (a header line of column names, RFC 4180 quoting) or JSON Lines (one object per row, NULL
/// as null). Throws InputError naming the file when it is not a plinth store.
void export_store(const std::filesystem::path& path, const std::string& table, bool jsonl,
                  std::ostream& out);

}  // namespace plinth
