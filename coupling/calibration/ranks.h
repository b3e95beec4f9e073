// SPDX-License-Identifier: MIT
#pragma once
// The MPI ranks a calibration spreads its independent runs over. MPI starts only when the
// process was launched by mpirun (or another MPI launcher); otherwise there is one rank and no
// MPI call is made, so one machine needs no mpirun.

#include <vector>

namespace ratchet::ranks {

/// Initialises MPI for its lifetime if a launcher started this process.
class Session {
public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

int rank(); ///< 0 without MPI
int size(); ///< 1 without MPI
void barrier();
/// The largest of each rank's value (every rank gets it).
int max(int value);
/// Element-wise sum over the ranks, in place (every rank gets the sum).
void sum(std::vector<double>& values);
/// End every rank (a failure on one rank would otherwise leave the others waiting).
[[noreturn]] void abort(int code);

} // namespace ratchet::ranks
