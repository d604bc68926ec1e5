// SPDX-License-Identifier: GPL-3.0-or-later
// How dear a line another core wrote is on this machine: a buffer is written on CPU 0, then read
// on CPU 0 and on CPU 1, by a chase through a random cycle of its cache lines (each load waits
// for the last: the latency) and by a sweep in order (the prefetchers help: the cost a line).
// Two threads' timings depend on it: where the two vCPUs share a cache, a line the other core
// wrote costs about as much as a local one; where they do not, the 2-thread times grow (see
// bench/README.md, Stage 2, tenth session). Run it beside a benchmark to tell which state the
// machine was in.
//
//   core_latency [KB ...]   (default 256 1024 4096)
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

// one cache line: the next line's index in the chase, and a word the sweep sums
struct alignas(64) Line {
  uint64_t next;
  uint64_t value;
};

// run f on CPU `cpu` (false where that CPU cannot be had)
template <typename F>
bool on_cpu(int cpu, const F& f) {
  bool pinned = false;
  std::thread t([&] {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pinned = pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
    if (pinned) {
      f();
    }
  });
  t.join();
  return pinned;
}

// nanoseconds a step of f(steps)
template <typename F>
double ns_per_step(size_t steps, const F& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f(steps);
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(t1 - t0).count() / double(steps);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<size_t> sizes_kb;
  for (int i = 1; i < argc; ++i) {
    char* end = nullptr;
    const unsigned long kb = std::strtoul(argv[i], &end, 10);
    if (end == argv[i] || *end != '\0' || kb < 4 || kb > (1ul << 22)) {
      std::fprintf(stderr, "core_latency: '%s' is not a size in KB from 4 to 4194304\n", argv[i]);
      return 2;
    }
    sizes_kb.push_back(kb);
  }
  if (sizes_kb.empty()) {
    sizes_kb = {256, 1024, 4096};
  }
  if (std::thread::hardware_concurrency() < 2) {
    std::fprintf(stderr, "core_latency: one CPU only, nothing to compare\n");
    return 2;
  }
  for (const size_t kb : sizes_kb) {
    const size_t n = kb * 1024 / sizeof(Line);
    std::vector<Line> lines(n);
    // a random cycle through all the lines
    std::vector<uint64_t> order(n);
    std::iota(order.begin(), order.end(), uint64_t(0));
    std::shuffle(order.begin(), order.end(), std::mt19937_64(1));
    uint64_t sink = 0;
    // write every line on CPU 0 (so it is modified in that core's cache)
    const auto write = [&] {
      for (size_t i = 0; i < n; ++i) {
        lines[order[i]].next = order[(i + 1) % n];
        lines[order[i]].value = i;
      }
    };
    const auto chase = [&](size_t steps) {
      uint64_t p = order[0];
      for (size_t i = 0; i < steps; ++i) {
        p = lines[p].next;
      }
      sink += p;
    };
    const auto sweep = [&](size_t) {
      uint64_t s = 0;
      for (size_t i = 0; i < n; ++i) {
        s += lines[i].value;
      }
      sink += s;
    };
    // each read right after a fresh write on CPU 0, on CPU 0 and then on CPU 1
    double chase_ns[2] = {0, 0}, sweep_ns[2] = {0, 0};
    for (int reader = 0; reader < 2; ++reader) {
      if (!on_cpu(0, write) || !on_cpu(reader, [&] { chase_ns[reader] = ns_per_step(n, chase); }) ||
          !on_cpu(0, write) || !on_cpu(reader, [&] { sweep_ns[reader] = ns_per_step(n, sweep); })) {
        std::fprintf(stderr, "core_latency: cannot run on CPU %d\n", reader);
        return 1;
      }
    }
    std::printf(
        "%6zu KB written on CPU 0: a random line read on CPU 0 %.1f ns, on CPU 1 %.1f ns; in "
        "order %.2f / %.2f ns a line%s\n",
        kb, chase_ns[0], chase_ns[1], sweep_ns[0], sweep_ns[1], sink == 42 ? " " : "");
  }
  return 0;
}
