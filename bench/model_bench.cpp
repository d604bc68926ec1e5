// SPDX-License-Identifier: GPL-3.0-or-later
// Stage 1 (model input and repair): whole loads from file, repair of a loaded mesh, and the
// face adjacency kernel alone, on the models of bench/models.bench. Counter: triangles/s.
#include <benchmark/benchmark.h>

#include "bench/bench_models.h"
#include "engine/repair.h"
#include "kernels/face_adjacency.h"

namespace plinth::bench {
namespace {

// the whole load: read, parse, triangulate, weld, dedupe, orient, measure
void BM_LoadModel(benchmark::State& state, const BenchModel* b) {
  for (auto _ : state) {
    for (const std::string& f : b->files) {
      benchmark::DoNotOptimize(load_model(f));
    }
  }
  state.SetItemsProcessed(state.iterations() * b->model.mesh.F.rows());
}

// repair of an already-loaded mesh (no parsing): weld, dedupe, adjacency, orientation
void BM_Repair(benchmark::State& state, const BenchModel* b) {
  for (auto _ : state) {
    Mesh m = b->model.mesh;
    RepairReport r;
    benchmark::DoNotOptimize(repair_mesh(m, 1e-9, r));
  }
  state.SetItemsProcessed(state.iterations() * b->model.mesh.F.rows());
}

// the dual graph alone
void BM_FaceAdjacency(benchmark::State& state, const BenchModel* b) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(face_adjacency(b->model.mesh.F, b->model.mesh.V.rows()));
  }
  state.SetItemsProcessed(state.iterations() * b->model.mesh.F.rows());
}

// register each benchmark for each model
const bool registered = [] {
  for (const BenchModel& b : bench_models()) {
    benchmark::RegisterBenchmark(("LoadModel/" + b.name).c_str(), BM_LoadModel, &b)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("Repair/" + b.name).c_str(), BM_Repair, &b)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("FaceAdjacency/" + b.name).c_str(), BM_FaceAdjacency, &b)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace plinth::bench
