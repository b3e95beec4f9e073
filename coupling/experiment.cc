// SPDX-License-Identifier: MIT
#include "coupling/experiment.h"

#include "coupling/base/units.h"

namespace ratchet {

void Experiment::declare(ParameterRegistry& r) {
  grains.declare(r);
  channel.declare(r);
  shaking.declare(r);
}

void Experiment::convert_to_internal_units() {
  if (channel.length_unit != "mm") return;
  const double d_s_mm = shaking.small_diameter_mm;
  for (double* length : {&channel.section_length, &channel.lower_width, &channel.offset,
                         &channel.wall_height, &shaking.amplitude})
    *length = units::length_from_mm(*length, d_s_mm);
  channel.length_unit = "d_s";
}

double Experiment::solid_volume(dem::Species s) const {
  const int count = s == dem::small ? grains.small_count : grains.big_count;
  return count * grains.mass(s) / (s == dem::small ? 1.0 : grains.density_ratio);
}

} // namespace ratchet
