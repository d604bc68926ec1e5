// SPDX-License-Identifier: GPL-3.0-or-later
// One libFuzzer binary per target (PLINTH_FUZZ_TARGET names it): a violated rule aborts, so
// libFuzzer keeps the input as a finding.
#include <tbb/global_control.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "tests/fuzz/fuzz_targets.h"

namespace {

// this binary's target
const plinth::fuzz::Target& target() {
  static const plinth::fuzz::Target* found = [] {
    for (const plinth::fuzz::Target& t : plinth::fuzz::targets()) {
      if (std::strcmp(t.name, PLINTH_FUZZ_TARGET) == 0) {
        return &t;
      }
    }
    std::fprintf(stderr, "no fuzz target named %s\n", PLINTH_FUZZ_TARGET);
    std::abort();
  }();
  return *found;
}

}  // namespace

// one thread: libFuzzer runs one input at a time, and targets fuzzed side by side share the cores
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  static tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  if (const plinth::fuzz::Violation v = target().run(bytes)) {
    std::fprintf(stderr, "plinth fuzz %s: %s\n", target().name, v->c_str());
    std::abort();
  }
  return 0;
}
