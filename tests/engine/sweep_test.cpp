// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/sweep.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <tbb/global_control.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/error.h"
#include "tests/test_files.h"

namespace plinth {
namespace {

namespace fs = std::filesystem;

// three objects (one that is not there) on a table and a shelf, a grid of clicks
SweepSpec small_sweep() {
  SweepSpec spec;
  spec.objects = sweep_models({"gen:cube", "gen:mug", (test::temp_dir() / "missing.off").string()});
  spec.envs = sweep_models({"gen:table", "gen:shelf"});
  spec.clicks = parse_click_set("grid:0.25");
  spec.place.clearance = false;
  spec.batch = 8;
  return spec;
}

// a table of a store as JSON rows without the columns that are times
std::vector<nlohmann::json> rows_without_times(const fs::path& db, const std::string& table) {
  std::ostringstream out;
  export_store(db, table, true, out);
  std::vector<nlohmann::json> rows;
  std::istringstream in(out.str());
  for (std::string line; std::getline(in, line);) {
    nlohmann::json row = nlohmann::json::parse(line);
    for (const char* time : {"time_s", "load_s", "cluster_s", "cache"}) {
      row.erase(time);
    }
    rows.push_back(row);
  }
  return rows;
}

// run `spec` into a fresh store at `db`
SweepSummary run_into(const SweepSpec& spec, const fs::path& db) {
  ResultStore store(db);
  return run_sweep(spec, store);
}

TEST(Sweep, EveryJobIsOneRowAndABadModelFailsOnlyItsOwnJobs) {
  const fs::path db = test::temp_dir() / "sweep.db";
  std::vector<SweepProgress> seen;
  ResultStore store(db);
  const SweepSummary s =
      run_sweep(small_sweep(), store, [&](const SweepProgress& p) { seen.push_back(p); });
  EXPECT_EQ(store.job_count(), s.jobs);
  EXPECT_EQ(s.ran, s.jobs);
  EXPECT_EQ(s.models, 5);
  EXPECT_EQ(s.failed_models, 1);
  // a third of the jobs are the missing object's, failed with its error
  EXPECT_EQ(s.jobs % 3, 0);
  EXPECT_EQ(s.failed, s.jobs / 3);
  EXPECT_GT(s.found, 0);
  const auto jobs = rows_without_times(db, "jobs");
  ASSERT_EQ(int64_t(jobs.size()), s.jobs);
  for (const nlohmann::json& j : jobs) {
    if (j["object"] == 2) {
      EXPECT_NE(j["error"].get<std::string>().find("missing.off"), std::string::npos);
      EXPECT_TRUE(j["x"].is_null());
    } else {
      EXPECT_TRUE(j["error"].is_null()) << j.dump();
      EXPECT_EQ(j["placements"].get<int>() > 0, !j["x"].is_null());
    }
  }
  const auto models = rows_without_times(db, "models");
  ASSERT_EQ(models.size(), 5u);
  EXPECT_EQ(models[0]["role"], "object");
  EXPECT_EQ(models[3]["role"], "env");
  EXPECT_TRUE(models[2]["error"].is_string());
  // progress: from nothing to everything, batch by batch
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(seen.front().done, 0);
  EXPECT_EQ(seen.back().done, s.jobs);
}

TEST(Sweep, OneAndTwoThreadsGiveTheSameStore) {
  std::vector<nlohmann::json> rows[2];
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    const fs::path db = test::temp_dir() / ("threads" + std::to_string(threads) + ".db");
    run_into(small_sweep(), db);
    rows[threads - 1] = rows_without_times(db, "jobs");
  }
  EXPECT_EQ(rows[0], rows[1]);
}

TEST(Sweep, ARerunResumesAndComputesOnlyWhatIsMissing) {
  const fs::path db = test::temp_dir() / "resume.db";
  const SweepSummary first = run_into(small_sweep(), db);
  const auto complete = rows_without_times(db, "jobs");
  // everything there: nothing runs
  const SweepSummary again = run_into(small_sweep(), db);
  EXPECT_EQ(again.ran, 0);
  EXPECT_EQ(again.skipped, first.jobs);
  // a third of the rows gone (as if never committed): only those run, and the store is whole
  {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(db.c_str(), &raw), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(raw, "DELETE FROM jobs WHERE id % 3 = 1", nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(raw);
  }
  const SweepSummary resumed = run_into(small_sweep(), db);
  EXPECT_EQ(resumed.ran, first.jobs / 3);
  EXPECT_EQ(rows_without_times(db, "jobs"), complete);
}

// asked to stop before the models have loaded (a signal at start-up): no model loads, nothing
// is written, no job is counted; a rerun then makes the whole store
TEST(Sweep, AStopWhileTheModelsLoadWritesNothing) {
  const fs::path whole = test::temp_dir() / "stop_whole.db";
  run_into(small_sweep(), whole);
  const fs::path db = test::temp_dir() / "stop_loading.db";
  {
    ResultStore store(db);
    const std::atomic<bool> stop{true};
    const SweepSummary s = run_sweep(small_sweep(), store, {}, &stop);
    EXPECT_TRUE(s.stopped);
    EXPECT_EQ(s.sweep_jobs, 0);
    EXPECT_EQ(s.ran, 0);
    EXPECT_EQ(store.job_count(), 0);
    EXPECT_TRUE(store.models().empty());
    EXPECT_TRUE(store.value("fingerprint").empty());
  }
  const SweepSummary rerun = run_into(small_sweep(), db);
  EXPECT_FALSE(rerun.stopped);
  EXPECT_EQ(rerun.skipped, 0);
  EXPECT_EQ(rows_without_times(db, "jobs"), rows_without_times(whole, "jobs"));
}

TEST(Sweep, ShardsMergedEqualTheWholeSweep) {
  const fs::path whole = test::temp_dir() / "whole.db";
  const SweepSummary all = run_into(small_sweep(), whole);
  std::vector<fs::path> parts;
  int64_t jobs = 0;
  for (int k = 0; k < 3; ++k) {
    SweepSpec spec = small_sweep();
    spec.shard = k;
    spec.shards = 3;
    parts.push_back(test::temp_dir() / ("shard" + std::to_string(k) + ".db"));
    const SweepSummary s = run_into(spec, parts.back());
    EXPECT_EQ(s.sweep_jobs, all.jobs);
    jobs += s.jobs;
  }
  EXPECT_EQ(jobs, all.jobs);
  // two shards joined: a part; all three: the whole sweep, row for row
  const fs::path joined = test::temp_dir() / "joined.db";
  EXPECT_LT(merge_stores(joined, {parts[0], parts[1]}).rows, all.jobs);
  const MergeSummary m = merge_stores(joined, {parts[2], parts[1]});
  EXPECT_EQ(m.rows, all.jobs);
  EXPECT_EQ(rows_without_times(joined, "jobs"), rows_without_times(whole, "jobs"));
  EXPECT_EQ(rows_without_times(joined, "models"), rows_without_times(whole, "models"));
  // a shard's store is not resumed as the whole sweep, nor joined with another sweep's
  EXPECT_THROW(run_into(small_sweep(), parts[0]), InputError);
  SweepSpec other = small_sweep();
  other.clicks = parse_click_set("grid:0.3");
  const fs::path foreign = test::temp_dir() / "foreign.db";
  run_into(other, foreign);
  try {
    merge_stores(joined, {foreign});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), foreign.string());
  }
}

TEST(Sweep, TheStoreReadsBackItsRowsAndHowItsModelsLoad) {
  SweepSpec spec = small_sweep();
  spec.objects[1].load.longest_side = 0.15;
  spec.objects[1].contact_points_O = {{0.0, 0.0, 0.0}};
  spec.envs[1].parts = {{"gen:shelf", Eigen::Isometry3d(Eigen::Translation3d(1, 2, 0)), 0.5}};
  spec.envs[1].source = "a posed shelf";
  spec.envs[1].clicks = parse_click_set("random:5:3");
  const fs::path db = test::temp_dir() / "readback.db";
  run_into(spec, db);
  const ResultStore store(db);
  // the job rows as the export has them
  const std::vector<JobRow> jobs = store.jobs();
  const auto exported = rows_without_times(db, "jobs");
  ASSERT_EQ(jobs.size(), exported.size());
  int64_t found = 0;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const JobRow& j = jobs[k];
    const nlohmann::json& e = exported[k];
    EXPECT_EQ(j.id, e["id"].get<int64_t>());
    EXPECT_EQ(j.env, e["env"].get<int>());
    EXPECT_EQ(j.placements, e["placements"].get<int64_t>());
    EXPECT_EQ(j.rejected[size_t(PlacementTest::kStability)],
              e["rejected_stability"].get<int64_t>());
    EXPECT_EQ(j.error.empty(), e["error"].is_null());
    EXPECT_EQ(j.has_best, !e["x"].is_null());
    if (j.has_best) {
      ++found;
      EXPECT_DOUBLE_EQ(j.best.margin, e["margin"].get<double>());
      EXPECT_DOUBLE_EQ(j.best.X_WO.translation().z(), e["z"].get<double>());
      EXPECT_NEAR(Eigen::Quaterniond(j.best.X_WO.linear()).w(), e["qw"].get<double>(), 1e-12);
    }
  }
  EXPECT_GT(found, 0);
  const std::vector<ModelRow> models = store.models();
  ASSERT_EQ(models.size(), 5u);
  EXPECT_EQ(models[1].source, "gen:mug");
  EXPECT_EQ(models[4].source, "a posed shelf");
  EXPECT_NE(models[2].error.find("missing.off"), std::string::npos);
  // the description: each model as it loads again
  const nlohmann::json described = nlohmann::json::parse(store.value("spec"));
  EXPECT_EQ(click_set_text(click_set_from_json(described["clicks"])), click_set_text(spec.clicks));
  const SweepModel mug = sweep_model_from_json(described["objects"][1]);
  EXPECT_EQ(mug.load.longest_side, 0.15);
  ASSERT_EQ(mug.contact_points_O.size(), 1u);
  const SweepModel shelf = sweep_model_from_json(described["envs"][1]);
  ASSERT_EQ(shelf.parts.size(), 1u);
  EXPECT_EQ(shelf.parts[0].scale, 0.5);
  EXPECT_TRUE(shelf.parts[0].X_WP.isApprox(spec.envs[1].parts[0].X_WP));
  ASSERT_TRUE(shelf.clicks);
  EXPECT_EQ(click_set_text(*shelf.clicks), click_set_text(*spec.envs[1].clicks));
  EXPECT_THROW(sweep_model_from_json(nlohmann::json{{"source", "x"}}), std::invalid_argument);
  // a merged store keeps the description
  const fs::path joined = test::temp_dir() / "readback-joined.db";
  merge_stores(joined, {db});
  EXPECT_EQ(ResultStore(joined).value("spec"), store.value("spec"));
}

TEST(Sweep, APreparedModelIsUsedAsItIs) {
  SweepSpec spec = small_sweep();
  const fs::path db_loaded = test::temp_dir() / "loaded.db";
  run_into(spec, db_loaded);
  // the table handed over prepared: the same rows, and its own instance in use
  std::shared_ptr<const PlacementModel> table = load_placement_model("gen:table");
  spec.envs[0].prepared = table;
  const fs::path db_prepared = test::temp_dir() / "prepared.db";
  run_into(spec, db_prepared);
  EXPECT_EQ(rows_without_times(db_prepared, "jobs"), rows_without_times(db_loaded, "jobs"));
  EXPECT_GE(table.use_count(), 2);  // the spec's copy and ours
}

TEST(Sweep, AJobPastTheTimeLimitIsARowSayingItTimedOutAndIsNotRunAgain) {
  SweepSpec spec = small_sweep();
  spec.place.time_limit_s = 1e-9;
  const fs::path db = test::temp_dir() / "limited.db";
  const SweepSummary s = run_into(spec, db);
  // every job that ran timed out (the missing object's failed before), each a row saying so
  EXPECT_EQ(s.failed, s.jobs);
  int64_t timed_out = 0;
  for (const nlohmann::json& row : rows_without_times(db, "jobs")) {
    timed_out += row["error"].get<std::string>().rfind("timed out", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(timed_out, s.jobs - s.jobs / 3);
  // the limit is no part of the sweep: a rerun with another resumes the store, running nothing
  spec.place.time_limit_s = 0;
  const SweepSummary again = run_into(spec, db);
  EXPECT_EQ(again.ran, 0);
}

TEST(Sweep, AStoreOfAnotherSweepIsAnErrorNamingIt) {
  const fs::path db = test::temp_dir() / "other.db";
  run_into(small_sweep(), db);
  SweepSpec other = small_sweep();
  other.clicks = parse_click_set("grid:0.3");
  try {
    run_into(other, db);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), db.string());
    EXPECT_NE(std::string(e.what()).find("another sweep"), std::string::npos);
  }
  // and a file that is not a store
  const fs::path text = test::temp_dir() / "not.db";
  std::ofstream(text) << "this is not SQLite\n";
  EXPECT_THROW(ResultStore{text}, InputError);
}

TEST(Sweep, PathsExpandFoldersRecursivelyAndGlobsSorted) {
  const fs::path root = test::temp_dir() / "psb";
  fs::create_directories(root / "db" / "1" / "m101");
  fs::create_directories(root / "db" / "0" / "m3");
  for (const fs::path& p :
       {root / "db" / "1" / "m101" / "m101.off", root / "db" / "0" / "m3" / "m3.off",
        root / "db" / "0" / "m3" / "m3.cla"}) {
    std::ofstream(p) << "OFF\n";
  }
  const auto objects = expand_model_paths({root.string()}, false);
  ASSERT_EQ(objects.size(), 2u);  // the .cla is no model
  EXPECT_NE(objects[0].find("m3.off"), std::string::npos);
  // a folder of environments is one scene; a glob its matches; gen: as it is
  EXPECT_EQ(expand_model_paths({root.string()}, true), std::vector<std::string>{root.string()});
  EXPECT_EQ(
      expand_model_paths({(root / "db" / "*" / "*" / "*.off").string(), "gen:cube"}, false).size(),
      3u);
  EXPECT_THROW(expand_model_paths({(root / "*.none").string()}, false), InputError);
  // a folder without models is an error naming it; a missing file is left to fail its jobs
  fs::create_directories(root / "empty");
  EXPECT_THROW(expand_model_paths({(root / "empty").string()}, false), InputError);
  EXPECT_EQ(expand_model_paths({(root / "gone.off").string()}, false).size(), 1u);
}

}  // namespace
}  // namespace plinth
