// SPDX-License-Identifier: GPL-3.0-or-later
// A sweep's report: one self-contained HTML page (its pictures beside it) that reads a result
// store: the models and their clustering beside the paper's Table I, where each object went on
// each environment, the clusters, the rejections, the stage timings and what failed.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace plinth {

/// How much a report shows.
struct ReportOptions {
  int max_heatmaps = 60;            ///< (object, environment) pairs pictured; the rest are a table
  int max_renders = 40;             ///< models pictured with their clusters (environments first)
  int image_width = 480;            ///< pixels
  std::filesystem::path cache_dir;  ///< clusters of the models loaded again; empty: none
};

/// What a report holds.
struct ReportSummary {
  std::filesystem::path index;  ///< the page
  int heatmaps = 0, renders = 0;
  int64_t jobs = 0, rows = 0;      ///< the sweep's jobs, and those in the store
  std::vector<std::string> notes;  ///< what could not be pictured, and why
};

/// Write the report of the store at `db` into the folder `out` (made if missing): index.html
/// and its pictures in out/images, no external fetches; the page is written last, whole
/// (through a temporary and a rename). The pictures need the models again: they are loaded as
/// the store's description of the sweep says (a model that no longer loads is noted, not
/// pictured). Throws InputError naming `db` when it is not a plinth store, and `out` when it
/// cannot be written.
ReportSummary write_report(const std::filesystem::path& db, const std::filesystem::path& out,
                           const ReportOptions& options = {});

}  // namespace plinth
