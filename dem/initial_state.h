// SPDX-License-Identifier: MIT
#pragma once
// Initial state: random overlap-free insertion of a mixed bed and settling under gravity, or a
// state read from a file (CSV here; the project's HDF5 snapshots are read by the I/O layer).

#include "coupling/base/parameter_registry.h"
#include "dem/dem_system.h"

#include <functional>
#include <string>
#include <vector>

namespace ratchet::dem {

struct InitialStateParameters {
  std::string source = "random"; ///< random | layered | csv | hdf5
  std::string file;              ///< for csv / hdf5
  int seed = 1;
  double insertion_packing = 0.25; ///< solid fraction of the loose inserted cloud
  bool settle = true;              ///< settle under gravity before shaking
  double settle_energy = 1e-5;     ///< kinetic energy per grain to stop settling [rho_s g d_s^4]
  double settle_max_time = 100.0;  ///< give up settling after this time [sqrt(d_s/g)]
  /// Largest overlap of a state read from a file: between two grains over their mean diameter,
  /// with a wall or the floor over the grain's diameter (derivation in declare()) [-].
  double overlap_tolerance = 0.05;

  void declare(ParameterRegistry& r);
};

/// Fill height of a bed: the highest grain top, and the mean over 2 x 2 d_s columns inside the
/// channel (each column's highest grain top; columns holding no grain centre are skipped).
struct FillHeight {
  double highest_top = 0, mean_column = 0;
};
FillHeight fill_height(const GrainStore& g, const ChannelGeometry& geometry);

/// Place n_s small and n_b big grains at random without overlap: in random species order, or
/// (source = layered) small grains below the big ones.
void insert_random(DemSystem& system, const SpeciesParameters& sp, const InitialStateParameters& p);

/// Read a CSV with one grain a line: exactly seven finite numbers x, y, z, vx, vy, vz, diameter
/// (channel frame, d_s units), separated by commas, semicolons or white space; '#' starts a
/// comment, and the first line that is neither empty nor a comment may be a header. The species
/// is taken from the diameter, 1 or grains/size ratio. Appends the grains to `g` and returns the
/// file line of each. Throws std::invalid_argument naming the file, the line, the column and
/// the value; a file without grains is an error too.
std::vector<int> read_csv_grains(GrainStore& g, const SpeciesParameters& sp,
                                 const std::string& path);
/// read_csv_grains into the system's grains.
void read_csv_state(DemSystem& system, const SpeciesParameters& sp, const std::string& path);

/// State files carry the species only through the diameter: throws std::invalid_argument when
/// grains/size ratio is too close to 1 to tell small from big grains and big grains are asked
/// for (`file`: the state file, for the message).
void check_species_distinguishable(const SpeciesParameters& sp, const std::string& file);

/// Where the grains of a state came from, for messages.
struct StateOrigin {
  std::string file;
  std::vector<int> lines; ///< the file line of each grain (text files); empty: by row
  /// "initial state/file = <file>", the start of every message about the state.
  std::string what() const;
  /// Grain i as the user finds it in the file: "line 12", or "grain 11 (row 11 of /position)".
  std::string grain(std::size_t i) const;
};

/// A state file defines the grains, and the case's counts must agree with it (they size the
/// run, the wall-height check and the continuum layers, and parameters.prm records them): throws
/// std::invalid_argument giving the counts found and the --set that makes them agree.
void check_grain_counts(const GrainStore& g, const SpeciesParameters& sp,
                        const StateOrigin& origin);

/// Checks a bed read from a file before a run starts from it: not empty, every position and
/// velocity finite, every grain centre inside the channel footprint and at most the wall height
/// above the floor, no grain poking into a wall or the floor by more than overlap_tolerance x
/// its diameter, no pair overlapping by more than overlap_tolerance x their mean diameter, no
/// two grains at one place. A cell grid keeps it O(N). Throws std::invalid_argument naming the
/// file, the grain(s), the value and the limit.
void check_bed(const GrainStore& g, const ChannelGeometry& geometry, const StateOrigin& origin,
               double overlap_tolerance);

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
