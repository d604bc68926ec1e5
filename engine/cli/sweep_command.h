// SPDX-License-Identifier: GPL-3.0-or-later
// plinth sweep's run: one process, or one rank of several when mpirun started it.
#pragma once

#include <functional>
#include <string>

#include "engine/sweep.h"

namespace plinth {

/// The store a rank of an MPI sweep writes (beside `db`, kept for a resume): DB.rank-K-of-N,
/// K 1-based.
std::string rank_store_path(const std::string& db, int rank, int ranks);

/// A run_sweep progress callback that reports on standard error: a live line on a terminal, a
/// line every 10 s otherwise, with `label` before it and the jobs counted as `unit`.
std::function<void(const SweepProgress&)> progress_printer(const std::string& label,
                                                           const std::string& unit = "jobs");

/// Files a complete sweep's jobs table is exported to ("": none).
struct SweepExports {
  std::string csv, jsonl;
};

/// Run `spec` into the store `db` on `threads` worker threads (0: every core, or under MPI the
/// cores of this machine shared among its ranks), reporting progress on standard error (a live
/// line on a terminal, a line every 10 s otherwise) and a summary on standard output. Launched by
/// mpirun as N ranks, rank K runs shard K of N into its own store and rank 1 merges them into
/// `db` when all succeeded. A complete store (of the whole sweep) is then exported to
/// `exports`. Returns the exit code; throws as run_sweep does, and InputError naming a rank's
/// store.
int run_sweep_command(SweepSpec spec, const std::string& db, int threads,
                      const SweepExports& exports = {});

}  // namespace plinth
