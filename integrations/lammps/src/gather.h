// Rows of doubles from every rank, gathered on rank 0 (the plugin's output files).
#pragma once

#include <mpi.h>

#include <cstddef>
#include <numeric>
#include <vector>

namespace dembreak_lammps {

/// Every rank's `mine`, concatenated in rank order on rank 0 (empty elsewhere); collective.
inline std::vector<double> gather_rows(MPI_Comm world, const std::vector<double>& mine) {
  int me = 0, nprocs = 1;
  MPI_Comm_rank(world, &me);
  MPI_Comm_size(world, &nprocs);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(nprocs)), offsets(counts.size(), 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (me == 0) {
    std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
    all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
  }
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
              0, world);
  return all;
}

/// Every rank's `mine`, concatenated in rank order on every rank; collective.
inline std::vector<double> allgather_rows(MPI_Comm world, const std::vector<double>& mine) {
  int nprocs = 1;
  MPI_Comm_size(world, &nprocs);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(nprocs)), offsets(counts.size(), 0);
  MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::vector<double> all(static_cast<std::size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                 MPI_DOUBLE, world);
  return all;
}

} // namespace dembreak_lammps
