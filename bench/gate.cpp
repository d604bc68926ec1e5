// SPDX-License-Identifier: GPL-3.0-or-later
// The timing-regression gate's workload (bench/gate.sh): one stage of plinth's pipeline on fixed
// generated models, on one thread, its work between callgrind's collection toggles, so that the
// instructions counted are the stage's alone and the same from run to run.
//
//   plinth_gate STAGE [--extra-work]   run STAGE (under valgrind --tool=callgrind
//                                      --collect-atstart=no: count it)
//   plinth_gate --wall                 every stage's wall time beside a calibration loop's
//   plinth_gate --stages               the stages' names
//
// --extra-work runs the stage's work once more than it counts on (a deliberately slowed stage,
// which the gate must catch).
#include <tbb/global_control.h>
#include <valgrind/callgrind.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/clusters.h"
#include "engine/heatmap.h"
#include "engine/heatmap_image.h"
#include "engine/model.h"
#include "engine/placement.h"
#include "engine/sweep.h"
#include "kernels/face_adjacency.h"

namespace {

using namespace plinth;

constexpr int kRepeats = 4;  // each stage's work runs this many times (one more: --extra-work)

// a stage: what it prepares (not counted) and what it does (counted)
struct Stage {
  const char* name;
  std::function<std::function<void()>()> prepare;
};

// a fresh temporary store's path
std::filesystem::path fresh_store(const char* name) {
  const std::filesystem::path db =
      std::filesystem::temp_directory_path() / (std::string("plinth_gate_") + name + ".db");
  remove_store(db);
  return db;
}

const std::vector<Stage>& stages() {
  static const std::vector<Stage> list = {
      {"load", [] { return [] { load_model("gen:mug:segments=96"); }; }},
      {"adjacency",
       [] {
         auto m = std::make_shared<Model>(load_model("gen:mug:segments=192"));
         return [m] { face_adjacency(m->mesh.F, m->mesh.V.rows()); };
       }},
      {"clustering",
       [] {
         auto m = std::make_shared<Model>(load_model("gen:mug:segments=128"));
         return [m] { cluster_model(m->mesh); };
       }},
      {"place",
       [] {
         std::shared_ptr<const PlacementModel> object = load_placement_model("gen:mug");
         std::shared_ptr<const PlacementModel> env = load_placement_model("gen:shelf");
         return [object, env] {
           PlacementOptions options;
           options.all = true;
           place(*object, *env, {0.1, 0.15, 0.42}, options);
         };
       }},
      {"sweep",
       [] {
         return [] {
           SweepSpec spec;
           spec.objects = sweep_models({"gen:cube", "gen:l_shape"});
           spec.envs = sweep_models({"gen:table"});
           spec.clicks = parse_click_set("grid:0.2");
           spec.place.clearance = false;
           ResultStore store(fresh_store("sweep"));
           run_sweep(spec, store);
         };
       }},
      {"heatmap",
       [] {
         std::shared_ptr<const PlacementModel> object = load_placement_model("gen:cube:side=0.06");
         std::shared_ptr<const PlacementModel> env =
             load_placement_model("gen:plate_with_hole:size=0.5,hole=0.12");
         return [object, env] {
           HeatmapOptions options;
           options.resolution = 0.05;
           options.place.full_support = true;
           options.db = fresh_store("heatmap");
           compute_heatmap(object, env, options);
         };
       }},
      {"render",
       [] {
         std::shared_ptr<const PlacementModel> env = load_placement_model("gen:shelf");
         return [env] {
           const TopView view = top_view(*env, {0, 0, -1}, 0.4);
           render_top_view(*env, view, heatmap_layout(view, {240, 0}));
         };
       }},
  };
  return list;
}

// a fixed arithmetic loop: the machine's speed now, for the wall-clock ratios
double calibration_s() {
  const auto start = std::chrono::steady_clock::now();
  volatile double x = 1.0;
  for (int k = 0; k < 20'000'000; ++k) {
    x = x * 1.0000001 + 1e-9;
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  // one thread: the counts must not depend on scheduling
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  if (argc == 2 && std::strcmp(argv[1], "--stages") == 0) {
    for (const Stage& s : stages()) {
      std::printf("%s\n", s.name);
    }
    return 0;
  }
  if (argc == 2 && std::strcmp(argv[1], "--wall") == 0) {
    // each stage's wall time over the calibration loop's, the loop timed before and after
    const double before = calibration_s();
    std::vector<std::pair<const char*, double>> times;
    for (const Stage& s : stages()) {
      const std::function<void()> work = s.prepare();
      const auto start = std::chrono::steady_clock::now();
      for (int k = 0; k < kRepeats; ++k) {
        work();
      }
      times.emplace_back(
          s.name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    const double calibration = 0.5 * (before + calibration_s());
    for (const auto& [name, t] : times) {
      std::printf("%s %.6f %.4f\n", name, t, t / calibration);
    }
    return 0;
  }
  const bool extra = argc == 3 && std::strcmp(argv[2], "--extra-work") == 0;
  if (argc < 2 || argc > 3 || (argc == 3 && !extra)) {
    std::fprintf(stderr, "usage: plinth_gate STAGE [--extra-work] | --wall | --stages\n");
    return 2;
  }
  for (const Stage& s : stages()) {
    if (s.name != std::string(argv[1])) {
      continue;
    }
    // prepared (and warmed once), then counted
    const std::function<void()> work = s.prepare();
    work();
    CALLGRIND_TOGGLE_COLLECT;
    for (int k = 0; k < kRepeats + (extra ? 1 : 0); ++k) {
      work();
    }
    CALLGRIND_TOGGLE_COLLECT;
    return 0;
  }
  std::fprintf(stderr, "plinth_gate: no stage %s (plinth_gate --stages lists them)\n", argv[1]);
  return 2;
}
