// SPDX-License-Identifier: GPL-3.0-or-later
// A sweep described in a YAML file: objects, environments (files, folders, globs, generated
// models, scenes composed of posed parts), clicks, the robot, the placement thresholds and the
// outputs. The README's "Sweep specs" section documents every key.
#pragma once

#include <filesystem>
#include <string>

#include "engine/sweep.h"

namespace plinth {

/// What a sweep spec file gives beyond the sweep itself.
struct SweepSpecFile {
  SweepSpec spec;
  std::string db;     ///< output.db ("" when the file names none)
  std::string csv;    ///< output.csv: the jobs table exported when the sweep is complete
  std::string jsonl;  ///< output.jsonl: likewise, as JSON Lines
  int threads = 0;    ///< threads (0: every core)
};

/// Read the sweep spec at `path`. Relative paths in it are relative to the file's folder;
/// `${NAME}` in a path is the environment variable NAME (`${PLINTH_DATASETS}` defaults to the
/// shared datasets folder). Throws InputError naming the file and the key (`objects[2].scale`)
/// for a YAML syntax error, an unknown key, a bad value or a missing required key, and naming a
/// model or robot file that cannot be read.
SweepSpecFile read_sweep_spec(const std::filesystem::path& path);

/// The same from YAML text, relative paths against `folder`; `name` is what errors call it.
SweepSpecFile parse_sweep_spec(const std::string& yaml, const std::string& name,
                               const std::filesystem::path& folder);

}  // namespace plinth
