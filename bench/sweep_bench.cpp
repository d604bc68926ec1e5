// SPDX-License-Identifier: GPL-3.0-or-later
// Sweep throughput (engine/sweep into a fresh SQLite store per run): jobs per second on 1 and 2
// threads. With the shared datasets: the first 8 PSB models (longest side 0.2 m) on the MORSE
// IKEA_table_TORSBY and Shelf_1 at 16 random clicks each (256 jobs); without them, generated
// objects on a generated table and shelf.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <filesystem>

#include "engine/datasets_path.h"
#include "engine/sweep.h"

namespace plinth::bench {
namespace {

// the sweep measured
SweepSpec bench_sweep() {
  SweepSpec spec;
  spec.clicks = parse_click_set("random:16:1");
  LoadOptions object_load;
  object_load.longest_side = 0.2;
  if (const auto data = shared_datasets()) {
    std::vector<std::string> psb = expand_model_paths({(*data / "psb").string()}, false);
    psb.resize(std::min<size_t>(psb.size(), 8));
    spec.objects = sweep_models(psb, object_load);
    const std::filesystem::path furniture = *data / "scenes" / "morse" / "furnitures";
    spec.envs = sweep_models(
        {(furniture / "IKEA_table_TORSBY.off").string(), (furniture / "Shelf_1.off").string()});
  } else {
    spec.objects = sweep_models({"gen:cube", "gen:mug", "gen:box", "gen:cylinder"}, object_load);
    spec.envs = sweep_models({"gen:table", "gen:shelf"});
  }
  return spec;
}

void BM_Sweep(benchmark::State& state) {
  const SweepSpec spec = bench_sweep();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const std::filesystem::path db = std::filesystem::temp_directory_path() / "plinth_sweep_bench.db";
  int64_t jobs = 0;
  for (auto _ : state) {
    state.PauseTiming();
    remove_store(db);
    state.ResumeTiming();
    ResultStore store(db);
    jobs += run_sweep(spec, store).ran;
  }
  state.SetItemsProcessed(jobs);
  state.counters["jobs_per_s"] = benchmark::Counter(double(jobs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep)
    ->Name("Sweep/psb8_table_shelf_16clicks")
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace plinth::bench
