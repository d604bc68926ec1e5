// SPDX-License-Identifier: GPL-3.0-or-later
// The main of every benchmark suite: plinth's own process setting first, so the figures are
// what plinth runs with.
#include <benchmark/benchmark.h>

#include "engine/process_memory.h"

int main(int argc, char** argv) {
  plinth::keep_freed_memory();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
