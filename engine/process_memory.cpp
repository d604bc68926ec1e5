// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/process_memory.h"

#include <malloc.h>

namespace plinth {

bool keep_freed_memory() {
  // serve every block from the heap (mallopt caps the mmap threshold at 32 MiB, less than one
  // large model's arrays, so mmap is turned off instead) and never trim the heap
  const bool mmap_ok = mallopt(M_MMAP_MAX, 0) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  return mmap_ok && trim_ok;
}

}  // namespace plinth
