// SPDX-License-Identifier: MIT
#include "coupling/calibration/ranks.h"

#include <cstdlib>
#include <mpi.h>

namespace ratchet::ranks {

namespace {
bool started = false;

/// Set by the launchers of Open MPI, MPICH/Hydra and PMIx.
bool launched_by_mpirun() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}
} // namespace

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpirun()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  started = true;
}

Session::~Session() {
  if (started) MPI_Finalize();
  started = false;
}

int rank() {
  int r = 0;
  if (started) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  int s = 1;
  if (started) MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void barrier() {
  if (started) MPI_Barrier(MPI_COMM_WORLD);
}

int max(int value) {
  if (started) MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return value;
}

void sum(std::vector<double>& values) {
  if (started && !values.empty())
    MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM,
                  MPI_COMM_WORLD);
}

void abort(int code) {
  if (started) MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

} // namespace ratchet::ranks
