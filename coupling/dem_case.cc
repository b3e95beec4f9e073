// SPDX-License-Identifier: MIT
#include "coupling/dem_case.h"

#include "coupling/base/parameter_error.h"

#include <cmath>
#include <fstream>
#include <sstream>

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

dem::ChannelGeometry DemCase::prepare() {
  experiment.convert_to_internal_units();
  const auto& shaking = experiment.shaking;
  const auto& species = experiment.grains;
  const auto& channel = experiment.channel;
  const dem::ChannelGeometry geometry = [&] {
    try {
      return dem::ChannelGeometry(channel);
    } catch (const std::invalid_argument& e) {
      throw ParameterError(e.what());
    }
  }();
  if (shaking.frequency_rpm <= 0 && run.cycles > 0)
    throw ParameterError("shaking/frequency = " + format_number(shaking.frequency_rpm) +
                         " must be > 0 to run shaking cycles (allowed (0, 10000] rpm)");
  // Big grains must pass the narrowest cross-section, the junction of two sections.
  double narrowest = 1e300;
  for (int k = 0; k <= 400; ++k)
    narrowest = std::min(narrowest, geometry.width(geometry.length() * k / 400.0 * 0.999999));
  if (species.size_ratio >= narrowest)
    throw ParameterError("grains/size ratio = " + format_number(species.size_ratio) +
                         ": big grains cannot fit through the narrowest channel width " +
                         format_number(narrowest) + " (allowed size ratio < channel width)");
  // The settled bed (random close packing, solid fraction about 0.6) must lie below the walls.
  const double volume = experiment.solid_volume(dem::small) + experiment.solid_volume(dem::big);
  const double bed = volume / (0.6 * geometry.area(0, geometry.length()));
  if (bed >= channel.wall_height)
    throw ParameterError("channel/wall height = " + format_number(channel.wall_height) +
                         " is below the settled bed height " + format_number(bed) +
                         " (grains volume / (0.6 x base area)); allowed: wall height > " +
                         format_number(bed));
  if (initial.source != "random") {
    if (initial.file.empty())
      throw ParameterError("initial state/file is empty but initial state/source = " +
                           initial.source + " needs a file");
    std::ifstream f(initial.file);
    if (!f) throw ParameterError("initial state/file = " + initial.file + " cannot be opened");
  }
  return geometry;
}

} // namespace ratchet
