// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace plinth {

/// Have the C allocator keep freed memory for reuse instead of returning it to the system.
///
/// plinth allocates and frees the same large arrays (adjacency, clusters) model after model;
/// by default glibc hands blocks over 128 KiB back to the system on free, so every model pays
/// for first-touching its memory again (about 2.7 ms per MB on the CI machines: on the TUM
/// kitchen this was most of the clustering time). Called once at the start of plinth and of its
/// benchmarks. Returns false when the allocator refused a setting (nothing breaks then).
bool keep_freed_memory();

}  // namespace plinth
