// SPDX-License-Identifier: GPL-3.0-or-later
// SIGTERM and SIGINT (a scheduler's time limit, Ctrl-C) as a request to stop that long runs
// (sweeps, heatmaps) check, so they commit what finished and leave nothing half-written.
#pragma once

#include <atomic>
#include <csignal>

namespace plinth {

/// Set by SIGTERM and SIGINT while a StopOnSignals lives.
extern std::atomic<bool> stop_requested;

/// While alive, SIGTERM and SIGINT set stop_requested instead of ending the process; the old
/// handlers come back after.
class StopOnSignals {
 public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction old_term_ {
  }, old_int_{};
};

/// The exit code of a run stopped by a signal: 128 + SIGTERM, as a terminated process's.
inline constexpr int kStoppedExit = 128 + SIGTERM;

}  // namespace plinth
