// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cli/sweep_command.h"

#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "engine/cli/mpi_world.h"
#include "engine/cli/stop_signals.h"
#include "engine/error.h"
#include "engine/file_bytes.h"
#include "engine/result_store.h"

namespace plinth {
namespace {

// what a stopped sweep says, and its exit code (128 + SIGTERM, as a terminated process's)
int stopped_exit(const SweepSummary& s, const std::string& db) {
  if (s.sweep_jobs == 0) {
    std::fprintf(stderr,
                 "plinth: stopped by a signal while the models loaded: 0 jobs of this run "
                 "committed to %s; rerun the same command to resume\n",
                 db.c_str());
    return kStoppedExit;
  }
  std::fprintf(stderr,
               "plinth: stopped by a signal: %lld jobs of this run committed to %s, %lld left; "
               "rerun the same command to resume\n",
               static_cast<long long>(s.ran), db.c_str(),
               static_cast<long long>(s.jobs - s.skipped - s.ran));
  return kStoppedExit;
}

}  // namespace

std::function<void(const SweepProgress&)> progress_printer(const std::string& label,
                                                           const std::string& unit) {
  const bool tty = isatty(fileno(stderr)) != 0;
  auto last_line = std::make_shared<double>(-1e9);
  return [tty, last_line, label, unit](const SweepProgress& p) {
    const bool end = p.done == p.total;
    if (!tty && !end && p.elapsed_s - *last_line < 10) {
      return;
    }
    *last_line = p.elapsed_s;
    const double rate = double(p.done - p.skipped) / std::max(p.elapsed_s, 1e-9);
    const double eta = rate > 0 ? double(p.total - p.done) / rate : 0;
    std::fprintf(stderr, "%s%s%lld/%lld %s, %.1f %s/s, ETA %.0f s%s", tty ? "\r" : "",
                 label.c_str(), static_cast<long long>(p.done), static_cast<long long>(p.total),
                 unit.c_str(), rate, unit.c_str(), eta, tty && !end ? "   " : "\n");
    std::fflush(stderr);
  };
}

namespace {

// the summary lines of a sweep (of a shard, of every rank)
void print_summary(const SweepSpec& spec, const SweepSummary& s, const std::string& db,
                   const std::string& split) {
  std::printf("sweep        %lld jobs (%zu objects x %zu environments x their clicks)",
              static_cast<long long>(s.sweep_jobs), spec.objects.size(), spec.envs.size());
  std::printf("%s in %s\n", split.c_str(), db.c_str());
  std::printf("ran          %lld (%lld committed before), %lld with a placement, %lld failed\n",
              static_cast<long long>(s.ran), static_cast<long long>(s.skipped),
              static_cast<long long>(s.found), static_cast<long long>(s.failed));
  std::printf("models       %lld, %lld failed to load\n", static_cast<long long>(s.models),
              static_cast<long long>(s.failed_models));
  std::printf("time         %.2f s, %.1f jobs/s\n", s.time_s,
              double(s.ran) / std::max(s.time_s, 1e-9));
}

// the worker-thread limit: `threads`, else every core (shared by `ranks_here` ranks)
std::optional<tbb::global_control> thread_limit(int threads, int ranks_here) {
  if (threads <= 0 && ranks_here <= 1) {
    return std::nullopt;
  }
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int n = threads > 0 ? threads : std::max(1, cores / ranks_here);
  return std::optional<tbb::global_control>(
      std::in_place, tbb::global_control::max_allowed_parallelism, size_t(n));
}

// the jobs table of the complete store `db` to the export files
void export_jobs(const std::string& db, const SweepExports& exports) {
  for (const auto& [path, jsonl] :
       {std::pair<std::string, bool>{exports.csv, false}, {exports.jsonl, true}}) {
    if (path.empty()) {
      continue;
    }
    std::ostringstream out;
    export_store(db, "jobs", jsonl, out);
    write_file_atomically(path, out.str());
    std::printf("exported     %s\n", path.c_str());
  }
}

// one rank of an MPI sweep: its shard into its own store, then rank 1 merges every rank's
// a store that failed while the sweep wrote to it (a full disk, a read-only folder): the error
// says that what was committed is kept and how to go on; other errors as they are
InputError with_resume_hint(const InputError& e) {
  if (e.problem().rfind("result store: ", 0) != 0) {
    return e;
  }
  return InputError(e.file(), e.problem() +
                                  "; the jobs committed before it are kept: rerun the same "
                                  "command to resume once the store can be written");
}

int run_rank(SweepSpec spec, const std::string& db, int threads, const SweepExports& exports,
             const MpiWorld& world) {
  if (spec.shards > 1) {
    throw std::invalid_argument(
        "--shard and mpirun both split the jobs: give --shard to single processes only");
  }
  const auto start = std::chrono::steady_clock::now();
  spec.shard = world.rank();
  spec.shards = world.size();
  const auto limit = thread_limit(threads, world.local_size());
  const std::string label =
      "rank " + std::to_string(world.rank() + 1) + " of " + std::to_string(world.size());

  // this rank's shard; an error is printed here and fails every rank
  SweepSummary s;
  int code = 0;
  try {
    // a stop request from here on ends the rank cleanly
    const StopOnSignals signals;
    ResultStore store(rank_store_path(db, world.rank(), world.size()));
    std::function<void(const SweepProgress&)> progress;
    if (world.rank() == 0) {
      progress = progress_printer(label + ": ");
    }
    s = run_sweep(spec, store, progress, &stop_requested);
    if (s.stopped) {
      code = stopped_exit(s, rank_store_path(db, world.rank(), world.size()));
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "plinth: error (%s): %s\n", label.c_str(), with_resume_hint(e).what());
    code = 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "plinth: error (%s): %s\n", label.c_str(), e.what());
    code = 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plinth: internal error (%s): %s\n", label.c_str(), e.what());
    code = 1;
  }
  const bool every_rank_ran = world.all(code == 0);
  const std::vector<int64_t> total = world.sum({s.jobs, s.ran, s.skipped, s.found, s.failed});
  if (!every_rank_ran) {
    if (world.rank() == 0) {
      std::fprintf(stderr,
                   "plinth: error: a rank failed; nothing merged into %s (each rank's store "
                   "keeps what it committed: rerun to resume)\n",
                   db.c_str());
    }
    return code != 0 ? code : 2;
  }
  if (world.rank() != 0) {
    return 0;
  }

  // rank 1: every rank's store into the one store
  std::vector<std::filesystem::path> parts;
  for (int r = 0; r < world.size(); ++r) {
    parts.emplace_back(rank_store_path(db, r, world.size()));
  }
  const MergeSummary merged = merge_stores(db, parts);
  s.jobs = total[0];
  s.ran = total[1];
  s.skipped = total[2];
  s.found = total[3];
  s.failed = total[4];
  s.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_summary(spec, s, db, ", " + std::to_string(world.size()) + " MPI ranks");
  std::printf("merged       %zu rank stores (%s.rank-*): %lld of %lld jobs\n", parts.size(),
              db.c_str(), static_cast<long long>(merged.rows), static_cast<long long>(merged.jobs));
  if (merged.rows != merged.jobs) {
    return 1;
  }
  export_jobs(db, exports);
  return 0;
}

}  // namespace

std::string rank_store_path(const std::string& db, int rank, int ranks) {
  return db + ".rank-" + std::to_string(rank + 1) + "-of-" + std::to_string(ranks);
}

int run_sweep_command(SweepSpec spec, const std::string& db, int threads,
                      const SweepExports& exports) {
  // launched as ranks: split the jobs among them
  if (launched_as_mpi_rank()) {
    const MpiWorld world;
    if (world.size() > 1) {
      return run_rank(std::move(spec), db, threads, exports, world);
    }
  }
  // else one process (the whole sweep or one shard)
  const auto limit = thread_limit(threads, 1);
  // a stop request from here on (the store opening, the models loading) ends the run cleanly
  SweepSummary s;
  {
    const StopOnSignals signals;
    ResultStore store(db);
    try {
      s = run_sweep(spec, store, progress_printer(""), &stop_requested);
    } catch (const InputError& e) {
      throw with_resume_hint(e);
    }
  }
  if (s.stopped) {
    return stopped_exit(s, db);
  }
  const std::string split = spec.shards > 1
                                ? ", shard " + std::to_string(spec.shard + 1) + "/" +
                                      std::to_string(spec.shards) + ": " + std::to_string(s.jobs)
                                : "";
  print_summary(spec, s, db, split);
  // the exports: of the whole sweep only
  if (spec.shards > 1 && !(exports.csv.empty() && exports.jsonl.empty())) {
    std::printf("exports      skipped for a shard: plinth export the merged store\n");
  } else {
    export_jobs(db, exports);
  }
  return 0;
}

}  // namespace plinth
