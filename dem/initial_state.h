// SPDX-License-Identifier: MIT
#pragma once
// Initial state: random overlap-free insertion of a mixed bed and settling under gravity, or a
// state read from a file (CSV here; the project's HDF5 snapshots are read by the I/O layer).

#include "coupling/base/parameter_registry.h"
#include "dem/dem_system.h"

#include <functional>
#include <string>

namespace ratchet::dem {

struct InitialStateParameters {
  std::string source = "random"; ///< random | csv | hdf5
  std::string file;              ///< for csv / hdf5
  int seed = 1;
  double insertion_packing = 0.25; ///< solid fraction of the loose inserted cloud
  bool settle = true;              ///< settle under gravity before shaking
  double settle_energy = 1e-5;     ///< kinetic energy per grain to stop settling [rho_s g d_s^4]
  double settle_max_time = 100.0;  ///< give up settling after this time [sqrt(d_s/g)]

  void declare(ParameterRegistry& r);
};

/// Fill height of a bed: the highest grain top, and the mean over 2 x 2 d_s columns inside the
/// channel (each column's highest grain top; columns holding no grain centre are skipped).
struct FillHeight {
  double highest_top = 0, mean_column = 0;
};
FillHeight fill_height(const GrainStore& g, const ChannelGeometry& geometry);

/// Place n_s small and n_b big grains at random without overlap, in random species order.
void insert_random(DemSystem& system, const SpeciesParameters& sp, const InitialStateParameters& p);

/// Read a CSV with one grain a line: x, y, z, vx, vy, vz, diameter (channel frame, d_s units;
/// a header line and '#' comments are skipped). Species is taken from the diameter.
void read_csv_state(DemSystem& system, const SpeciesParameters& sp, const std::string& path);

struct SettleResult {
  double time = 0;
  double kinetic_energy_per_grain = 0;
  bool converged = false;
};
/// Run without shaking until the kinetic energy per grain falls below the threshold.
/// progress(t, ke) is called now and then.
SettleResult settle(DemSystem& system, const InitialStateParameters& p,
                    const std::function<void(double, double)>& progress = {});

/// Translational plus rotational kinetic energy in the channel frame.
double kinetic_energy(const GrainStore& g);

} // namespace ratchet::dem
