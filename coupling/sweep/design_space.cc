// SPDX-License-Identifier: MIT
#include "coupling/sweep/design_space.h"

#include "coupling/base/parameter_error.h"
#include "dem/channel_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ratchet {

void DesignSpaceParameters::declare(ParameterRegistry& r) {
  RegistrySection s(r, "design sweep");
  r.add_list("taper angles", taper_angles, "degrees", 1, 89,
             "Taper angles alpha of the designs; empty: channel/taper angle. Section length, "
             "lower width and grains per base area stay (the paper's appendix A).");
  r.add_list("offsets", offsets, "d_s", 0, 1e4,
             "Axial offsets l_o of the sidewalls: 0 a regular channel, > 0 a staggered one; "
             "empty: the case's layout and offset.");
  r.add_list("sections", sections, "-", 1, 1000,
             "Numbers of sections (whole numbers); empty: channel/sections. The grains scale "
             "with the channel's base area.");
  r.add_list("fills", fills, "-", 0.01, 10,
             "Grains per unit base area, as a factor on the case's; empty: 1.");
  r.add_list("size ratios", size_ratios, "-", 1, 4,
             "Size ratios d_b/d_s; empty: grains/size ratio. Each species keeps its volume per "
             "base area (the big grains' count scales as 1/s_r^3), as the paper compares "
             "mixtures of equal weights at one fill height.");
  r.add_choice("outside calibration", outside, {"error", "skip"},
               "Design points no calibration covers (frequency, taper angle outside the "
               "tables, or an offset, fill or size ratio no table was calibrated at): error: "
               "list them and stop before any run; skip: run the others, list these in "
               "sweep.csv and write calibrate_missing.sh, the calibrations that would cover them.");
  r.add_choice("objective", objective, {"observed", "steady"},
               "Which sigma_s ranks the designs: at prediction/observation cycles (what DEM and "
               "the paper report) or at steady state.");
  r.add("observation cycles", observation_cycles, "cycles", 0, 1e7,
        "Shaking cycles after the start at which sigma_s is also reported, as "
        "prediction/observation cycles of 'ratchet predict'.");
  r.add_text("closure tables", closure_tables,
             "More calibrations' closures.csv (comma-separated), beside closures/table file "
             "(--closures); each with the calibration's parameters.prm beside it. Tables of "
             "one scene at several taper angles are interpolated linearly in alpha.");
  smoothing.declare(r, "design sweep");
}

std::string Design::label() const {
  char text[160];
  std::snprintf(text, sizeof text, "alpha = %g deg, l_o = %g, %d sections, fill %g, s_r = %g",
                taper_angle, offset, sections, fill, size_ratio);
  return text;
}

double base_area(const dem::ChannelParameters& channel) {
  const dem::ChannelGeometry g(channel);
  return g.area(0, g.length());
}

std::vector<Design> design_grid(const DesignSpaceParameters& p, const Experiment& base) {
  const dem::ChannelParameters& c = base.channel;
  if (c.layout == "polyline file" && (!p.taper_angles.empty() || !p.offsets.empty()))
    throw ParameterError("design sweep/taper angles and design sweep/offsets need a regular or "
                         "staggered channel; channel/layout = polyline file (allowed: empty "
                         "lists)");
  if (c.layout == "polyline file" && !p.sections.empty())
    throw ParameterError("design sweep/sections needs a regular or staggered channel: a "
                         "polyline file fixes the sections (allowed: an empty list)");
  // The base's value for an empty list; a value listed twice counts once.
  auto or_base = [](const std::vector<double>& v, double b) {
    std::vector<double> out;
    for (double x : v.empty() ? std::vector<double>{b} : v)
      if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
    return out;
  };
  for (double n : p.sections)
    if (n != std::round(n))
      throw ParameterError("design sweep/sections contains " + format_number(n) +
                           ": a number of sections is a whole number (allowed 1, 2, ..., 1000)");
  std::vector<Design> grid;
  for (double alpha : or_base(p.taper_angles, c.taper_angle_deg))
    for (double offset : or_base(p.offsets, c.layout == "staggered" ? c.offset : 0.0))
      for (double n : or_base(p.sections, c.sections))
        for (double fill : or_base(p.fills, 1.0))
          for (double sr : or_base(p.size_ratios, base.grains.size_ratio))
            grid.push_back({alpha, offset, fill, sr, static_cast<int>(n)});
  return grid;
}

Experiment design_experiment(const Experiment& base, const Design& d) {
  Experiment e = base;
  dem::ChannelParameters& c = e.channel;
  if (c.layout != "polyline file") {
    c.taper_angle_deg = d.taper_angle;
    c.layout = d.offset > 0 ? "staggered" : "regular";
    c.offset = d.offset;
  }
  c.sections = d.sections;
  e.grains.size_ratio = d.size_ratio;
  double area = 0;
  try {
    c.validate();
    area = base_area(c);
  } catch (const std::invalid_argument& err) {
    throw ParameterError("design " + d.label() + ": " + err.what());
  }
  const double scale = area / base_area(base.channel) * d.fill;
  e.grains.small_count = static_cast<int>(std::lround(base.grains.small_count * scale));
  // Another size ratio keeps the big grains' volume (the paper compares mixtures of equal
  // weights at a fill height in small diameters): their count scales as 1 / s_r^3.
  const double big_volume = std::pow(base.grains.size_ratio / d.size_ratio, 3);
  e.grains.big_count = static_cast<int>(std::lround(base.grains.big_count * scale * big_volume));
  return e;
}

} // namespace ratchet
