// SPDX-License-Identifier: GPL-3.0-or-later
// Heatmaps (engine/heatmap: the cells' surface points, then each cell placed through the sweep
// into a temporary store): cells per second. The case, with the shared datasets: the YCB
// mug on the TUM kitchen (all 102 parts), 128 x 128 clicks over the largest square of the
// kitchen's view, on 1 and 2 threads; and a heatmap row (128 cells across the generated table)
// everywhere.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <filesystem>

#include "engine/datasets_path.h"
#include "engine/heatmap.h"

namespace plinth::bench {
namespace {

// the two models, loaded and clustered once per process
struct Pair {
  std::shared_ptr<const PlacementModel> object, env;
};

const Pair* kitchen_pair() {
  static const Pair pair = [] {
    Pair p;
    if (const auto data = shared_datasets()) {
      p.object = load_placement_model((*data / "ycb" / "025_mug.ply").string());
      p.env = load_placement_model((*data / "scenes" / "morse" / "tum_kitchen").string());
    }
    return p;
  }();
  return pair.env ? &pair : nullptr;
}

// run `options` on `pair` and count the cells placed
void run(benchmark::State& state, const Pair& pair, const HeatmapOptions& options) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  int64_t cells = 0, placed = 0;
  for (auto _ : state) {
    const Heatmap map = compute_heatmap(pair.object, pair.env, options);
    cells += int64_t(map.value.size());
    placed += int64_t(map.value.size()) - map.counts[size_t(CellVerdict::kNoSurface)];
  }
  state.SetItemsProcessed(cells);
  state.counters["cells_per_s"] = benchmark::Counter(double(cells), benchmark::Counter::kIsRate);
  state.counters["placed_per_s"] = benchmark::Counter(double(placed), benchmark::Counter::kIsRate);
}

void BM_HeatmapKitchen128(benchmark::State& state) {
  const Pair* pair = kitchen_pair();
  if (!pair) {
    state.SkipWithError("no shared datasets (PLINTH_DATASETS)");
    return;
  }
  // the largest square of the kitchen's view, 128 cells a side
  const TopView view = top_view(*pair->env, {0, 0, -1});
  const double side = (view.hi - view.lo).minCoeff();
  const Eigen::Vector2d centre = 0.5 * (view.lo + view.hi);
  HeatmapOptions options;
  options.resolution = side / 128;
  options.region = Eigen::AlignedBox2d(centre.array() - 0.5 * side, centre.array() + 0.5 * side);
  run(state, *pair, options);
}
BENCHMARK(BM_HeatmapKitchen128)
    ->Name("Heatmap/ycb_mug_tum_kitchen_128x128")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

void BM_HeatmapRow(benchmark::State& state) {
  static const Pair pair{load_placement_model("gen:mug"), load_placement_model("gen:table")};
  // one row of 128 cells across the table's top
  HeatmapOptions options;
  options.resolution = 1.2 / 128;
  options.region = Eigen::AlignedBox2d(Eigen::Vector2d(-0.6, 0.1), Eigen::Vector2d(0.6, 0.109));
  run(state, pair, options);
}
BENCHMARK(BM_HeatmapRow)
    ->Name("Heatmap/row_of_128_gen_mug_on_gen_table")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace plinth::bench
