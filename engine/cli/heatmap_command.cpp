// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cli/heatmap_command.h"

#include <tbb/global_control.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "engine/cli/stop_signals.h"
#include "engine/cli/sweep_command.h"
#include "engine/file_bytes.h"
#include "engine/render.h"

namespace plinth {

std::string rejected_png_path(const std::string& png) {
  const std::filesystem::path p(png);
  const std::string ext = p.has_extension() ? p.extension().string() : ".png";
  return (p.parent_path() / (p.stem().string() + "-rejected" + ext)).string();
}

int run_heatmap_command(const HeatmapCommand& command) {
  // the pictures' size, checked before any work
  if (command.image.width < 160) {
    throw std::invalid_argument("--size: a heatmap picture must be at least 160 pixels wide");
  }
  const std::string rejected =
      command.rejected_png.empty() ? rejected_png_path(command.png) : command.rejected_png;
  if (rejected == command.png) {
    throw std::invalid_argument("--rejected-png must differ from --png");
  }
  std::optional<tbb::global_control> limit;
  if (command.threads > 0) {
    limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(command.threads));
  }
  // both models, loaded and clustered once
  const std::shared_ptr<const PlacementModel> object =
      load_placement_model(command.object, command.object_load, command.options.cache_dir);
  const std::shared_ptr<const PlacementModel> env =
      load_placement_model(command.env, command.env_load, command.options.cache_dir);
  // the cells, then the pictures and the JSON
  Heatmap map;
  {
    const StopOnSignals signals;
    map = compute_heatmap(object, env, command.options, progress_printer("heatmap: ", "cells"),
                          &stop_requested);
  }
  // stopped by a signal: no picture or JSON of a part of the cells
  if (map.stopped) {
    if (command.options.db.empty()) {
      std::fprintf(stderr,
                   "plinth: heatmap stopped by a signal: nothing written (give --db FILE to keep "
                   "the cells placed for a rerun)\n");
    } else {
      std::fprintf(stderr,
                   "plinth: heatmap stopped by a signal: nothing written; %lld cells of this run "
                   "committed to %s: rerun the same command to resume\n",
                   static_cast<long long>(map.committed), command.options.db.string().c_str());
    }
    return kStoppedExit;
  }
  const HeatmapLayout layout = heatmap_layout(map.view, command.image);
  const Image view = render_top_view(*env, map.view, layout);
  write_png(command.png, value_image(map, layout, view));
  write_png(rejected, verdict_image(map, layout, view));
  if (!command.json.empty()) {
    write_file_atomically(command.json, heatmap_json(map).dump() + "\n");
  }
  // the summary
  std::printf("heatmap      %d x %d cells of %g m over %s", map.width, map.height, map.resolution,
              map.env.c_str());
  if (map.view.level) {
    std::printf(" (the level at %.3f m)", *map.view.level);
  }
  std::printf("\nobject       %s\ncells       ", map.object.c_str());
  for (int v = 0; v < kCellVerdicts; ++v) {
    std::printf(" %s %lld", cell_verdict_name(CellVerdict(v)),
                static_cast<long long>(map.counts[size_t(v)]));
  }
  std::printf("\ntime         %.2f s\nwrote        %s, %s%s%s\n", map.time_s, command.png.c_str(),
              rejected.c_str(), command.json.empty() ? "" : ", ", command.json.c_str());
  return 0;
}

}  // namespace plinth
