// SPDX-License-Identifier: GPL-3.0-or-later
// plinth heatmap's run: load both models, map the cells, write the pictures and the JSON.
#pragma once

#include <string>

#include "engine/heatmap.h"
#include "engine/heatmap_image.h"
#include "engine/model.h"

namespace plinth {

/// What plinth heatmap was asked.
struct HeatmapCommand {
  std::string object, env;
  LoadOptions object_load, env_load;
  HeatmapOptions options;
  HeatmapImageOptions image;
  std::string png;           ///< the value map
  std::string rejected_png;  ///< the verdict map ("": beside png, -rejected before .png)
  std::string json;          ///< "": none
  int threads = 0;           ///< 0: every core
};

/// The verdict map's default path beside `png`: its name with -rejected before the extension.
std::string rejected_png_path(const std::string& png);

/// Run it: progress on standard error, a summary on standard output, the files written whole
/// (each through a temporary and a rename) once every cell is done. Returns the exit code;
/// throws InputError for bad files and std::invalid_argument for bad options.
int run_heatmap_command(const HeatmapCommand& command);

}  // namespace plinth
