// SPDX-License-Identifier: GPL-3.0-or-later
// Planar clustering (kernels/planar_clusters) on the models of bench/models.bench, warm: the
// mesh is loaded and repaired once, each iteration builds the face adjacency and clusters.
// Counters: triangles/s, clusters, and per merge made: the merge tests that needed a member
// scan (scans), the queue entries taken (pops), the plane fits (fits) and the share of merges
// the coplanar pre-pass made without the queue (coplanar).
// Each at 1 and 2 threads (wall time: the parts run at once); the clustering's median and 99th
// percentile call beside its mean.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "bench/bench_models.h"
#include "bench/call_times.h"
#include "bench/vsa_peer.h"
#include "kernels/cluster_bounds.h"
#include "kernels/planar_clusters.h"

namespace plinth::bench {
namespace {

// adjacency + clustering, 5 mm and 30 degrees, on state.range(0) threads, as the engine runs
// them (adjacent_planar_clusters: the adjacency beside the faces' planes). Besides the mean
// time a call (the benchmark's figure), the median and 99th percentile call (call_p50_ms,
// call_p99_ms): on a shared VM a few calls that the host holds up move the mean, not the median
void BM_PlanarClusters(benchmark::State& state, const BenchModel* b) {
  const Mesh& m = b->model.mesh;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  PlanarClusters c;
  std::vector<double> call_ms;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    AdjacentPlanarClusters both = adjacent_planar_clusters(m.V, m.F);
    call_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    c = std::move(both.clusters);
    benchmark::DoNotOptimize(both);
  }
  state.SetItemsProcessed(state.iterations() * m.F.rows());
  state.counters["call_p50_ms"] = quantile(call_ms, 0.5);
  state.counters["call_p99_ms"] = quantile(call_ms, 0.99);
  const ClusterBounds bounds = measure_cluster_bounds(m.V, m.F, c.face_cluster);
  state.counters["clusters"] = c.num_clusters;
  state.counters["max_slab_mm"] = bounds.max_slab * 1e3;
  state.counters["max_angle_deg"] = bounds.max_angle * 180 / M_PI;
  state.counters["scans"] = double(c.exact_checks) / double(std::max<int64_t>(1, c.merges));
  state.counters["pops"] = double(c.queue_pops) / double(std::max<int64_t>(1, c.merges));
  state.counters["fits"] = double(c.fits) / double(std::max<int64_t>(1, c.merges));
  state.counters["coplanar"] = double(c.coplanar_merges) / double(std::max<int64_t>(1, c.merges));
}

// the face adjacency alone (the dual graph the clustering walks), on state.range(0) threads
void BM_FaceAdjacency(benchmark::State& state, const BenchModel* b) {
  const Mesh& m = b->model.mesh;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  for (auto _ : state) {
    const FaceAdjacency adj = face_adjacency(m.F, m.V.rows());
    benchmark::DoNotOptimize(adj);
  }
  state.SetItemsProcessed(state.iterations() * m.F.rows());
}

// CGAL's VSA with as many proxies as plinth makes clusters, one thread (it is serial)
void BM_CgalVsa(benchmark::State& state, const BenchModel* b) {
  const Mesh& m = b->model.mesh;
  const PlanarClusters ours = planar_clusters(m.V, m.F, face_adjacency(m.F, m.V.rows()));
  std::optional<std::vector<int32_t>> proxies;
  for (auto _ : state) {
    proxies = vsa_face_proxies(m.V, m.F, size_t(ours.num_clusters));
    if (!proxies) {
      state.SkipWithError("not a valid CGAL Surface_mesh (non-manifold)");
      return;
    }
  }
  state.SetItemsProcessed(state.iterations() * m.F.rows());
  const ClusterBounds theirs = measure_cluster_bounds(m.V, m.F, *proxies);
  const ClusterBounds mine = measure_cluster_bounds(m.V, m.F, ours.face_cluster);
  state.counters["proxies"] = theirs.clusters;
  state.counters["vsa_max_slab_mm"] = theirs.max_slab * 1e3;
  state.counters["plinth_max_slab_mm"] = mine.max_slab * 1e3;
  state.counters["vsa_max_angle_deg"] = theirs.max_angle * 180 / M_PI;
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
    benchmark::RegisterBenchmark(("FaceAdjacency/" + b.name).c_str(), BM_FaceAdjacency, &b)
        ->Unit(benchmark::kMillisecond)
        ->ArgName("threads")
        ->Arg(1)
        ->Arg(2)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("CgalVsa/" + b.name).c_str(), BM_CgalVsa, &b)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->Repetitions(1);
  }
  return true;
}();

}  // namespace
}  // namespace plinth::bench
