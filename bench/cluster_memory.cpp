// SPDX-License-Identifier: GPL-3.0-or-later
// The memory the clustering takes per triangle: the peak of the heap blocks held at once during
// one face adjacency and planar clustering (adjacent_planar_clusters, as the engine calls it)
// of a loaded model, above what was held before it. Every malloc, calloc, realloc and free of
// the process (Eigen's, TBB's and the standard library's) goes through the counting wrappers
// below, which hand the work to glibc's own allocator.
//
//   cluster_memory MODEL   faces, clusters, peak bytes per triangle
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <exception>

#include "engine/model.h"
#include "kernels/planar_clusters.h"

extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* p);
}

namespace {

std::atomic<int64_t> held{0};  // bytes in blocks now
std::atomic<int64_t> peak{0};  // the most held since the last reset

// count a block in (or, negative, out)
void count(void* p, int64_t sign) {
  if (p == nullptr) {
    return;
  }
  const int64_t bytes = sign * int64_t(malloc_usable_size(p));
  const int64_t now = held.fetch_add(bytes) + bytes;
  int64_t seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
}

}  // namespace

// the allocator's entry points, counted
extern "C" {
void* malloc(size_t size) {
  void* p = __libc_malloc(size);
  count(p, 1);
  return p;
}
void* calloc(size_t n, size_t size) {
  void* p = __libc_calloc(n, size);
  count(p, 1);
  return p;
}
void* realloc(void* p, size_t size) {
  count(p, -1);
  void* q = __libc_realloc(p, size);
  count(q != nullptr ? q : (size == 0 ? nullptr : p), 1);
  return q;
}
void free(void* p) {
  count(p, -1);
  __libc_free(p);
}
void* memalign(size_t alignment, size_t size) {
  void* p = __libc_memalign(alignment, size);
  count(p, 1);
  return p;
}
void* aligned_alloc(size_t alignment, size_t size) { return memalign(alignment, size); }
int posix_memalign(void** out, size_t alignment, size_t size) {
  *out = memalign(alignment, size);
  return *out != nullptr || size == 0 ? 0 : ENOMEM;
}
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: cluster_memory MODEL\n");
    return 2;
  }
  try {
    const plinth::Model model = plinth::load_model(argv[1]);
    const int64_t faces = model.mesh.F.rows();
    // the peak over the call, above what the loaded model holds
    const int64_t before = held.load();
    peak.store(before);
    int32_t clusters = 0;
    {
      const plinth::AdjacentPlanarClusters both =
          plinth::adjacent_planar_clusters(model.mesh.V, model.mesh.F);
      clusters = both.clusters.num_clusters;
    }
    std::printf("%s: %lld faces, %d clusters, %.0f bytes per triangle at the peak\n", argv[1],
                (long long)faces, clusters,
                double(peak.load() - before) / double(std::max<int64_t>(1, faces)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cluster_memory: %s: %s\n", argv[1], e.what());
    return 1;
  }
  return 0;
}
