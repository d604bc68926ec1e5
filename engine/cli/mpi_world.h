// SPDX-License-Identifier: GPL-3.0-or-later
// The MPI world a sweep runs in when a launcher (mpirun, srun) starts plinth as several ranks:
// its rank and size and the two collective steps a sweep needs. MPI sits in this file alone, so
// that only the command line links it; a build without MPI says so when launched as ranks.
#pragma once

#include <cstdint>
#include <vector>

namespace plinth {

/// Whether a launcher started this process as a rank (Open MPI's, PMI's or PMIx's variables are
/// in its environment), so that the sweep must split its jobs with the other ranks.
bool launched_as_mpi_rank();

/// The joined MPI world, from construction (MPI_Init) to destruction (MPI_Finalize).
class MpiWorld {
 public:
  /// Join the world. Throws std::runtime_error when plinth was built without MPI.
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ranks on this machine (this one among them), to share its cores.
  int local_size() const { return local_size_; }
  /// Whether `ok` holds on every rank; every rank must call it.
  bool all(bool ok) const;
  /// Each of `values` summed over the ranks; every rank must call it with as many.
  std::vector<int64_t> sum(const std::vector<int64_t>& values) const;

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace plinth
