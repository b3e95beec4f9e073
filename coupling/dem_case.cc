// SPDX-License-Identifier: MIT
#include "coupling/dem_case.h"

#include "coupling/base/input_file.h"
#include "coupling/base/parameter_error.h"
#include "coupling/io/hdf5_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ratchet {

void OutputParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "output");
  r.add_text("directory", directory,
             "Output folder; --output-dir overrides it. It must not exist unless --force or "
             "--resume is given.");
  r.add("snapshots", snapshots, "Write particle snapshots (HDF5 + XDMF for ParaView).");
}

void DemCase::declare(ParameterRegistry& r) {
  experiment.declare(r);
  contact.declare(r);
  integration.declare(r);
  initial.declare(r);
  diagnostics.declare(r);
  run.declare(r);
  output.declare(r);
}

namespace {

dem::ChannelGeometry build_channel(const dem::ChannelParameters& channel) {
  try {
    return dem::ChannelGeometry(channel);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
}

/// Big grains must pass the narrowest cross-section, the junction of two sections.
void check_grains_fit(const dem::SpeciesParameters& species, const dem::ChannelGeometry& geometry) {
  double narrowest = 1e300;
  for (int k = 0; k <= 400; ++k)
    narrowest = std::min(narrowest, geometry.width(geometry.length() * k / 400.0 * 0.999999));
  if (species.size_ratio >= narrowest)
    throw ParameterError("grains/size ratio = " + format_number(species.size_ratio) +
                         ": big grains cannot fit through the narrowest channel width " +
                         format_number(narrowest) + " (allowed size ratio < channel width)");
}

/// The settled bed (random close packing, solid fraction about 0.6) must lie below the walls.
void check_walls_above_bed(const Experiment& experiment, const dem::ChannelGeometry& geometry) {
  const double volume = experiment.solid_volume(dem::small) + experiment.solid_volume(dem::big);
  const double bed = volume / (0.6 * geometry.area(0, geometry.length()));
  const double wall_height = experiment.channel.wall_height;
  if (bed >= wall_height)
    throw ParameterError("channel/wall height = " + format_number(wall_height) +
                         " is below the settled bed height " + format_number(bed) +
                         " (grains volume / (0.6 x base area)); allowed: wall height > " +
                         format_number(bed));
}

/// The window of the cycle averages must lie inside the run and be long enough to hold a
/// sample; otherwise every window mean comes out null at the end of a long run.
void check_averaging_window(const dem::DiagnosticsParameters& diagnostics,
                            const dem::RunParameters& run) {
  const double from = diagnostics.average_from_cycle, to = diagnostics.average_to_cycle;
  const double cycles = run.cycles;
  // The run ends within half a step of run/cycles, possibly before it: a window from there on
  // may hold no sample. From 0 it always holds the start row.
  if (from > 0 && from >= cycles)
    throw ParameterError(
        "diagnostics/average from cycle = " + format_number(from) +
        " is not before the end of the run, run/cycles = " + format_number(cycles) +
        ", so the averaging window holds no sample (allowed: average from cycle "
        "< run/cycles; for this run e.g. --set \"diagnostics/average from cycle=" +
        format_number(0.5 * cycles) + "\", or a longer run/cycles)");
  if (to < 0) return; // to the end of the run
  if (to < from)
    throw ParameterError("diagnostics/average to cycle = " + format_number(to) +
                         " is before diagnostics/average from cycle = " + format_number(from) +
                         " (allowed: -1 for the end of the run, or a cycle after the start)");
  const double sample_interval = 1.0 / diagnostics.samples_per_cycle;
  if (from > 0 && to - from < sample_interval) // from 0 the start row is in the window
    throw ParameterError("diagnostics/average to cycle = " + format_number(to) +
                         " - average from cycle = " + format_number(from) +
                         " is shorter than one sample interval, 1 / diagnostics/samples per "
                         "cycle = " +
                         format_number(sample_interval) +
                         " cycles, so the window may hold no sample (allowed: a window at least "
                         "that long, or -1 for the end of the run)");
  if (to > cycles)
    throw ParameterError("diagnostics/average to cycle = " + format_number(to) +
                         " is beyond the end of the run, run/cycles = " + format_number(cycles) +
                         " (allowed: -1 for the end of the run, or at most run/cycles; e.g. "
                         "--set \"diagnostics/average to cycle=-1\")");
}

/// The broad search (dem/broad_search.cc) cuts the channel into cells one largest diameter plus
/// the skin wide: a periodic channel needs three along its length, and the cell table must fit
/// in memory. Checked here because the search runs inside a parallel region, where an error
/// cannot be reported.
void check_search_cells(const Experiment& experiment, const dem::IntegrationParameters& integration,
                        const dem::ChannelGeometry& geometry) {
  const double cell = std::max(1.0, experiment.grains.size_ratio) + integration.skin;
  const double along = geometry.length() / cell;
  if (geometry.periodic() && along < 3)
    throw ParameterError("channel/periodic = true needs a channel at least 3 search cells long: "
                         "L_t = " +
                         format_number(geometry.length()) + " < 3 x (largest diameter + " +
                         "integration/skin) = " + format_number(3 * cell) +
                         " (allowed: more sections, longer sections or a smaller skin)");
  const double across = (geometry.x_max() - geometry.x_min()) / cell + 3;
  const double up = std::min(4096.0, experiment.channel.wall_height / cell + 2);
  const double cells = (along + 3) * across * up;
  constexpr double max_cells = 2e8; // 4 bytes each: 800 MB of cell table
  if (cells > max_cells)
    throw ParameterError("the channel needs " + format_number(cells) +
                         " search cells (length x width x wall height in cells of largest "
                         "diameter + integration/skin = " +
                         format_number(cell) + "), more than the " + format_number(max_cells) +
                         " allowed: check the channel's lengths and channel/length unit");
}

int hardware_threads() {
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return static_cast<int>(std::thread::hardware_concurrency());
#endif
}

/// More threads than the machine has only make the step barriers spin: use all it has.
void clamp_threads(dem::IntegrationParameters& integration) {
  const int available = hardware_threads();
  if (available <= 0 || integration.threads <= available) return;
  std::printf("note: integration/threads = %d is more than the %d hardware threads of this "
              "machine; using %d\n",
              integration.threads, available, available);
  std::fflush(stdout);
  integration.threads = available;
}

/// A state file read here exactly as the run will read it (the path as given, so relative to
/// the working directory), then checked: its grain counts against the case and its bed against
/// the channel, so that --validate catches what would otherwise fail or mislead mid-run.
void check_state_file(const DemCase& c, const dem::ChannelGeometry& geometry) {
  const auto& initial = c.initial;
  const auto& species = c.experiment.grains;
  if (initial.file.empty())
    throw ParameterError("initial state/file is empty but initial state/source = " +
                         initial.source + " needs a file");
  dem::StateOrigin origin{initial.file, {}};
  dem::GrainStore grains;
  try {
    dem::check_species_distinguishable(species, initial.file);
    if (initial.source == "csv") {
      origin.lines = dem::read_csv_grains(grains, species, initial.file);
    } else {
      open_input_file(origin.what(), initial.file); // missing or a directory: say so
      try {
        io::read_snapshot(initial.file, species, grains);
      } catch (const std::runtime_error& e) {
        throw std::invalid_argument(origin.what() +
                                    " cannot be read as a Ratchet snapshot: " + e.what());
      }
    }
    dem::check_bed(grains, geometry, origin, initial.overlap_tolerance);
    dem::check_grain_counts(grains, species, origin);
  } catch (const std::invalid_argument& e) {
    throw ParameterError(e.what());
  }
}

} // namespace

dem::ChannelGeometry DemCase::prepare() {
  experiment.convert_to_internal_units();
  const auto& species = experiment.grains;
  const dem::ChannelGeometry geometry = build_channel(experiment.channel);
  if (experiment.shaking.frequency_rpm <= 0 && run.cycles > 0)
    throw ParameterError("shaking/frequency = " + format_number(experiment.shaking.frequency_rpm) +
                         " must be > 0 to run shaking cycles (allowed (0, 10000] rpm)");
  check_grains_fit(species, geometry);
  check_search_cells(experiment, integration, geometry);
  check_averaging_window(diagnostics, run);
  clamp_threads(integration);
  const bool inserted = initial.source == "random" || initial.source == "layered";
  if (inserted && species.small_count + species.big_count == 0)
    throw ParameterError("grains/small count + grains/big count = 0: there is nothing to shake "
                         "(allowed: at least one grain)");
  if (!inserted && !state_file_checked) {
    check_state_file(*this, geometry);
    state_file_checked = true;
  }
  check_walls_above_bed(experiment, geometry);
  return geometry;
}

} // namespace ratchet
