// SPDX-License-Identifier: MIT
// Lengths written in mm become the same nondimensional channel as lengths written in d_s.
#include "coupling/dem_case.h"
#include "coupling/io/parameter_file.h"
#include "dem/channel_geometry.h"

#include <gtest/gtest.h>

namespace ratchet {
namespace {

struct Parsed {
  io::ParameterFile file;
  DemCase c;
  Parsed(std::initializer_list<const char*> overrides) {
    c.declare(file);
    for (const char* o : overrides) file.apply_override(o);
    c.experiment.convert_to_internal_units();
  }
};

TEST(LengthUnit, MillimetresGiveTheSameChannelAsGrainDiameters) {
  // The paper's 60-degree channel: L_s = 25.115 d_s = 125.575 mm for d_s = 5 mm, and so on.
  Parsed in_d{"channel/section length=25.115", "channel/lower width=14", "channel/wall height=40",
              "shaking/amplitude=14"};
  Parsed in_mm{"channel/length unit=mm",         "shaking/small grain diameter=5",
               "channel/section length=125.575", "channel/lower width=70",
               "channel/wall height=200",        "shaking/amplitude=70"};
  const dem::ChannelGeometry a(in_d.c.experiment.channel), b(in_mm.c.experiment.channel);
  // Tolerance: the only difference is one division by 5 per length, exact to a few ulp.
  const double tol = 1e-12;
  EXPECT_NEAR(a.length(), b.length(), tol * a.length());
  for (double y : {0.1, 10.0, 30.0, 60.0})
    EXPECT_NEAR(a.width(y), b.width(y), tol * a.width(y)) << "at y = " << y;
  EXPECT_NEAR(in_mm.c.experiment.channel.wall_height, 40.0, tol * 40);
  EXPECT_NEAR(in_mm.c.experiment.shaking.amplitude, 14.0, tol * 14);
  // The printed parameters keep what the user wrote.
  EXPECT_NE(in_mm.file.print().find("125.575"), std::string::npos);
}

} // namespace
} // namespace ratchet
