// SPDX-License-Identifier: GPL-3.0-or-later
// Planar clustering (kernels/planar_clusters) on the models of bench/models.bench, warm: the
// mesh is loaded and repaired once, each iteration builds the face adjacency and clusters.
// Counters: triangles/s, clusters, and the share of merge tests that needed a member scan.
// Each at 1 and 2 threads (wall time: the parts run at once).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "bench/bench_models.h"
#include "kernels/planar_clusters.h"

namespace plinth::bench {
namespace {

// adjacency + clustering, 5 mm and 30 degrees, on state.range(0) threads
void BM_PlanarClusters(benchmark::State& state, const BenchModel* b) {
  const Mesh& m = b->model.mesh;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  PlanarClusters c;
  for (auto _ : state) {
    const FaceAdjacency adj = face_adjacency(m.F, m.V.rows());
    c = planar_clusters(m.V, m.F, adj);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(state.iterations() * m.F.rows());
  state.counters["clusters"] = c.num_clusters;
  state.counters["scans"] = double(c.exact_checks) / double(std::max<int64_t>(1, c.merges));
}

// register one benchmark per model (the point cloud is left to the sweep benchmarks)
const bool registered = [] {
  for (const BenchModel& b : bench_models()) {
    if (b.model.from_cloud) {
      continue;
    }
    benchmark::RegisterBenchmark(("PlanarClusters/" + b.name).c_str(), BM_PlanarClusters, &b)
        ->Unit(benchmark::kMillisecond)
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace
}  // namespace plinth::bench

BENCHMARK_MAIN();
