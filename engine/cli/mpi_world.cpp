// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/cli/mpi_world.h"

#include <cstdlib>
#include <stdexcept>

#ifdef PLINTH_HAVE_MPI
#include <mpi.h>
#endif

namespace plinth {

bool launched_as_mpi_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(name) != nullptr) {
      return true;
    }
  }
  return false;
}

#ifdef PLINTH_HAVE_MPI

MpiWorld::MpiWorld() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  // the ranks that share this machine's memory
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

MpiWorld::~MpiWorld() { MPI_Finalize(); }

bool MpiWorld::all(bool ok) const {
  int mine = ok ? 1 : 0, every = 0;
  MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return every != 0;
}

std::vector<int64_t> MpiWorld::sum(const std::vector<int64_t>& values) const {
  std::vector<int64_t> total(values.size(), 0);
  MPI_Allreduce(values.data(), total.data(), int(values.size()), MPI_INT64_T, MPI_SUM,
                MPI_COMM_WORLD);
  return total;
}

#else

MpiWorld::MpiWorld() {
  throw std::runtime_error(
      "plinth was launched as an MPI rank but built without MPI (install libopenmpi-dev and "
      "rebuild), or run it once with --shard K/N per job instead");
}

MpiWorld::~MpiWorld() = default;

bool MpiWorld::all(bool ok) const { return ok; }

std::vector<int64_t> MpiWorld::sum(const std::vector<int64_t>& values) const { return values; }

#endif

}  // namespace plinth
