// SPDX-License-Identifier: GPL-3.0-or-later
// The clustering call by call: adjacent_planar_clusters (adjacency + clustering, 5 mm and 30
// degrees, as cluster_bench times it) on one model, CALLS times in a row, each call timed on its
// own. Prints the median, mean and 99th percentile call (the first calls, while the heap and the
// caches fill, left out), the counts of the last call, and a hash of its face_cluster: two builds
// that cluster alike print the same hash. bench/ab.sh alternates two builds of it; bench/variant.sh
// builds it with another kernels/planar_clusters.cpp. Freed memory is kept for reuse, as plinth
// and the benchmarks keep it (bench_main.cpp): without that every call pays page faults.
//
//   cluster_calls MODEL [THREADS [CALLS]]   (defaults 2 and 200; MODEL a file or a name of
//                                           bench/models.bench)
#include <tbb/global_control.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_models.h"
#include "bench/call_times.h"
#include "engine/model.h"
#include "engine/process_memory.h"
#include "kernels/planar_clusters.h"

namespace {

// a whole positive number from an argument, or 0
long positive(const char* text) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  return end != text && *end == '\0' && v > 0 ? v : 0;
}

// the mesh of MODEL: the file, or else the bench model of that name (null: neither)
const plinth::Mesh* find_mesh(const std::string& name, plinth::Model& loaded) {
  if (std::filesystem::exists(name)) {
    loaded = plinth::load_model(name);
    return &loaded.mesh;
  }
  for (const plinth::bench::BenchModel& b : plinth::bench::bench_models()) {
    if (b.name == name) {
      return &b.model.mesh;
    }
  }
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  const long threads = argc > 2 ? positive(argv[2]) : 2;
  const long calls = argc > 3 ? positive(argv[3]) : 200;
  if (argc < 2 || argc > 4 || threads == 0 || calls == 0) {
    std::fprintf(stderr,
                 "usage: cluster_calls MODEL [THREADS [CALLS]]  (MODEL: a file, or a name of "
                 "bench/models.bench; THREADS and CALLS whole numbers above 0)\n");
    return 2;
  }
  plinth::keep_freed_memory();
  try {
    plinth::Model loaded;
    const plinth::Mesh* mesh = find_mesh(argv[1], loaded);
    if (mesh == nullptr) {
      std::fprintf(stderr, "cluster_calls: %s: no such file, nor a model of bench/models.bench\n",
                   argv[1]);
      return 1;
    }
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    // each call timed on its own
    std::vector<double> call_ms;
    plinth::PlanarClusters last;
    for (long i = 0; i < calls; ++i) {
      const auto start = std::chrono::steady_clock::now();
      plinth::AdjacentPlanarClusters both = plinth::adjacent_planar_clusters(mesh->V, mesh->F);
      call_ms.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
      last = std::move(both.clusters);
    }
    // the statistics of the calls after the first ten (or the first half, of fewer than 20)
    const std::vector<double> kept(call_ms.begin() + std::min<long>(10, calls / 2), call_ms.end());
    double mean = 0;
    for (const double t : kept) {
      mean += t / double(kept.size());
    }
    const double median = plinth::bench::quantile(kept, 0.5);
    const double p99 = plinth::bench::quantile(kept, 0.99);
    // FNV-1a over the face clusters
    uint64_t hash = 1469598103934665603ull;
    for (const int32_t c : last.face_cluster) {
      hash = (hash ^ uint32_t(c)) * 1099511628211ull;
    }
    std::printf(
        "%s: %lld faces, %ld threads, %zu calls kept of %ld: median %.3f ms, mean %.3f ms, p99 "
        "%.3f ms; %d clusters, %lld merges, %lld pops, %lld fits; hash %016llx\n",
        argv[1], (long long)mesh->F.rows(), threads, kept.size(), calls, median, mean, p99,
        last.num_clusters, (long long)last.merges, (long long)last.queue_pops, (long long)last.fits,
        (unsigned long long)hash);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cluster_calls: %s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
