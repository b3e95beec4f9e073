// SPDX-License-Identifier: MIT
// Channel geometry against its formulas, single contacts at corners and joints, and a shaken
// run that keeps every grain in.
#include "coupling/base/units.h"
#include "dem/initial_state.h"
#include "tests/dem/test_support.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

namespace ratchet::dem {
namespace {

ChannelParameters paper_channel(double alpha) {
  ChannelParameters c;
  c.sections = 5;
  c.section_length = 25.115;
  c.lower_width = 14;
  c.taper_angle_deg = alpha;
  return c;
}

TEST(Geometry, UpperWidthsOfThePaperChannels) {
  // Appendix A: u_w = 64.23, 43.0, 27.46 for alpha = 45, 60, 75 (quoted to 2 decimals).
  EXPECT_NEAR(paper_channel(45).upper_width(), 64.23, 0.005);
  EXPECT_NEAR(paper_channel(60).upper_width(), 43.0, 0.005);
  EXPECT_NEAR(paper_channel(75).upper_width(), 27.46, 0.005);
}

TEST(Geometry, RegularChannelWidthsLengthsAndArea) {
  const auto p = paper_channel(60);
  const ChannelGeometry g(p);
  const double lw = p.lower_width, uw = p.upper_width(), ls = p.section_length;
  EXPECT_DOUBLE_EQ(g.length(), 5 * ls);
  EXPECT_DOUBLE_EQ(g.section_length(), ls);
  for (int k = 0; k < 5; ++k)
    for (double s : {0.0, 0.25, 0.5, 0.99}) {
      const double y = k * ls + s * ls;
      EXPECT_NEAR(g.width(y), lw + (uw - lw) * s, 1e-9) << "y = " << y;
      EXPECT_NEAR(g.left_x(y), -0.5 * g.width(y), 1e-9); // symmetric about x = 0
    }
  EXPECT_NEAR(g.area(0, g.length()), 5 * ls * 0.5 * (lw + uw), 1e-8);
  // Closed loop: 5 slanted + 4 steps per side, two end walls.
  EXPECT_EQ(g.segments().size(), 2u * (5 + 4) + 2u);
  EXPECT_TRUE(g.contains(0, 1));
  EXPECT_FALSE(g.contains(0.5 * lw + 0.01, 1e-3));
  EXPECT_FALSE(g.contains(0, -0.1));
}

TEST(Geometry, StaggeredChannelOffsetsOneSidewall) {
  auto p = paper_channel(60);
  p.layout = "staggered";
  p.offset = 0.5 * p.section_length;
  const ChannelGeometry g(p);
  const ChannelGeometry regular(paper_channel(60));
  for (double y = p.offset + 0.1; y < g.length(); y += 1.7) {
    EXPECT_NEAR(g.left_x(y), regular.left_x(y), 1e-9);
    EXPECT_NEAR(g.right_x(y), regular.right_x(y - p.offset), 1e-9) << "y = " << y;
  }
  p.offset = 0.6 * p.section_length;
  EXPECT_THROW(ChannelGeometry{p}, std::invalid_argument);
}

TEST(Geometry, PeriodicChannelHasTheStepAtTheSeam) {
  auto p = paper_channel(60);
  p.periodic = true;
  const ChannelGeometry g(p);
  EXPECT_NEAR(g.width(0), p.lower_width, 1e-9);
  EXPECT_NEAR(g.width(g.length() - 1e-9), p.upper_width(), 1e-6);
  EXPECT_NEAR(g.width(g.length() + 1.0), g.width(1.0), 1e-9);
  EXPECT_EQ(g.segments().size(), 2u * (5 + 5)); // a step at y = 0 on each side, no end walls
}

TEST(Geometry, PeriodicWallDistanceSeesTheImageOfTheSeamStep) {
  // Just below y = L_t near the wide end, the step at the seam (y = 0 = L_t) is 0.2 away.
  auto p = paper_channel(60);
  p.periodic = true;
  const ChannelGeometry g(p);
  const double x = 0.5 * p.upper_width() - 2.0, y = g.length() - 0.2;
  EXPECT_NEAR(g.wall_distance(x, y), 0.2, 1e-9);
  EXPECT_NEAR(g.wall_distance(x, y + g.length()), 0.2, 1e-9);
}

TEST(Geometry, PeriodicInsertionKeepsGrainsOffTheWalls) {
  ChannelParameters c;
  c.periodic = true;
  const ChannelGeometry geo(c);
  SpeciesParameters sp;
  ContactParameters cp;
  IntegrationParameters ip;
  ShakingParameters sh;
  DemSystem sys(sp, cp, geo, ip, sh);
  insert_random(sys, sp, InitialStateParameters{});
  const GrainStore& g = sys.grains();
  for (std::size_t i = 0; i < g.size(); ++i)
    ASSERT_GE(geo.wall_distance(g.x[i], g.y[i]), g.radius[i]) << "grain " << i;
  sys.prepare();
  EXPECT_LT(sys.max_overlap(), 1e-12); // nothing overlaps, across the seam included
}

// The file is written here from the paper's description (each section widens linearly from
// l_w to u_w = l_w + 2 L_s cot(alpha), then steps back), not by the code that builds the
// regular layout, so the reader and the generator are checked against each other.
TEST(Geometry, PolylineFileReproducesTheGeneratedChannel) {
  const auto p = paper_channel(45);
  const ChannelGeometry generated(p);
  const double lw = p.lower_width, ls = p.section_length;
  const double uw = lw + 2 * ls / std::tan(45.0 * 3.14159265358979323846 / 180.0);
  const std::string path = ::testing::TempDir() + "/walls.txt";
  {
    std::ofstream f(path);
    f.precision(17);
    f << "# left then right\n";
    for (const char* side : {"left", "right"}) {
      const double sign = std::string(side) == "left" ? -1 : 1;
      for (int k = 0; k < 5; ++k) // narrow at each section's start, wide at its end
        f << side << " " << sign * 0.5 * lw << " " << k * ls << "\n"
          << side << " " << sign * 0.5 * uw << " " << (k + 1) * ls << "\n";
    }
  }
  auto q = p;
  q.layout = "polyline file";
  q.sidewall_file = path;
  const ChannelGeometry read(q);
  // Tolerance: the vertices are written with 17 digits; W is linear between them.
  for (double y = 0.05; y < generated.length(); y += 0.9) {
    const double s = y / ls - std::floor(y / ls);
    EXPECT_NEAR(read.width(y), lw + (uw - lw) * s, 1e-9) << "y = " << y;
    EXPECT_NEAR(read.width(y), generated.width(y), 1e-9) << "y = " << y;
  }
  EXPECT_NEAR(read.area(0, read.length()), generated.area(0, generated.length()), 1e-8);
}

/// Static grain at (x, y), gravity off: the force after one evaluation.
struct StaticForce {
  double fx, fy, fz;
};
StaticForce force_at(const ChannelGeometry& geo, double x, double y, double z = 5) {
  SpeciesParameters sp;
  ContactParameters cp;
  IntegrationParameters ip;
  ip.threads = 1;
  ShakingParameters sh;
  DemSystem sys(sp, cp, geo, ip, sh);
  sys.gravity = 0;
  sys.grains().add(sp, small, x, y, z);
  sys.prepare();
  return {sys.grains().fx[0], sys.grains().fy[0], sys.grains().fz[0]};
}

TEST(Geometry, ConvexCornerGivesOneContact) {
  // Tooth tip of the right wall at (l_w/2, L_s): the end of the step and the start of the next
  // slanted stretch. A grain whose centre sees only the vertex gets one force k delta along
  // the line from the vertex, not one per segment.
  const auto p = paper_channel(60);
  const ChannelGeometry g(p);
  const double tipx = 0.5 * p.lower_width, tipy = p.section_length;
  const double x = tipx - 0.2, y = tipy - 0.2;
  const auto f = force_at(g, x, y);
  const double d = std::hypot(0.2, 0.2), delta = 0.5 - d;
  ContactParameters cp;
  EXPECT_NEAR(f.fx, -cp.normal_stiffness * delta * 0.2 / d, 1e-6);
  EXPECT_NEAR(f.fy, -cp.normal_stiffness * delta * 0.2 / d, 1e-6);
}

TEST(Geometry, FaceNextToAVertexShadowsTheVertex) {
  // Below the step, right of the tip: the step face is closest; the vertex of the adjacent
  // slanted segment is also within reach but must not add a second force.
  const auto p = paper_channel(60);
  const ChannelGeometry g(p);
  const double x = 0.5 * p.lower_width + 0.3, y = p.section_length - 0.3;
  const auto f = force_at(g, x, y);
  ContactParameters cp;
  EXPECT_NEAR(f.fx, 0.0, 1e-9);
  EXPECT_NEAR(f.fy, -cp.normal_stiffness * 0.2, 1e-6);
}

TEST(Geometry, JointOfCollinearSegmentsGivesOneContact) {
  // A straight right wall at x = 5 split into two segments at y = 10.
  std::vector<std::pair<double, double>> left{{-5, 0}, {-5, 20}};
  std::vector<std::pair<double, double>> right{{5, 0}, {5, 10}, {5, 20}};
  const ChannelGeometry g(left, right, 1, 40, false);
  const auto f = force_at(g, 4.7, 10.0);
  ContactParameters cp;
  EXPECT_NEAR(f.fx, -cp.normal_stiffness * 0.2, 1e-6);
  EXPECT_NEAR(f.fy, 0.0, 1e-9);
}

TEST(Geometry, ConcaveCornerGivesTwoFaceContacts) {
  // Inside the corner of an end wall (y = 0) and a straight sidewall (x = 5).
  std::vector<std::pair<double, double>> left{{-5, 0}, {-5, 20}};
  std::vector<std::pair<double, double>> right{{5, 0}, {5, 20}};
  const ChannelGeometry g(left, right, 1, 40, false);
  const auto f = force_at(g, 4.7, 0.4);
  ContactParameters cp;
  EXPECT_NEAR(f.fx, -cp.normal_stiffness * 0.2, 1e-6);
  EXPECT_NEAR(f.fy, cp.normal_stiffness * 0.1, 1e-6);
}

TEST(Geometry, ShakenAt130RpmLosesNoGrain) {
  ChannelParameters c; // the default (half-scale 60-degree) section, one of them
  c.sections = 1;
  const ChannelGeometry geo(c);
  SpeciesParameters sp;
  sp.small_count = 120, sp.big_count = 44;
  ContactParameters cp;
  IntegrationParameters ip;
  ShakingParameters sh;
  sh.frequency_rpm = 130;
  DemSystem sys(sp, cp, geo, ip, sh);
  InitialStateParameters init;
  insert_random(sys, sp, init);
  sys.prepare();
  init.settle_max_time = 10; // a loose bed is the harder case for containment
  settle(sys, init);
  sys.drive_start = sys.time;
  sys.drive.on = true;
  const int steps = static_cast<int>(std::ceil(sh.period() / sys.dt()));
  double z_max = 0;
  for (int k = 0; k < steps; k += 1000) {
    sys.advance(1000);
    for (std::size_t i = 0; i < sys.grains().size(); ++i)
      z_max = std::max(z_max, sys.grains().z[i]);
  }
  sys.rebuild(); // counts grains that left
  EXPECT_EQ(sys.lost[0] + sys.lost[1], 0u);
  EXPECT_EQ(sys.grains().size(), 164u);
  for (std::size_t i = 0; i < sys.grains().size(); ++i) {
    EXPECT_TRUE(geo.contains(sys.grains().x[i], sys.grains().y[i]));
    EXPECT_GT(sys.grains().z[i], 0.0);
  }
  EXPECT_LT(z_max, c.wall_height);
}

TEST(Geometry, LayeredInsertionPutsEverySmallGrainBelowEveryBigOne) {
  // The start of a calibration run: big over small, as the rapid vertical sorting leaves the
  // bed (and in a periodic channel, where the insertion also tests the images).
  for (bool periodic : {false, true}) {
    ChannelParameters c;
    c.sections = 1;
    c.periodic = periodic;
    const ChannelGeometry geo(c);
    SpeciesParameters sp;
    sp.small_count = 250, sp.big_count = 91;
    ContactParameters cp;
    IntegrationParameters ip;
    ShakingParameters sh;
    DemSystem sys(sp, cp, geo, ip, sh);
    InitialStateParameters init;
    init.source = "layered";
    insert_random(sys, sp, init);
    const GrainStore& g = sys.grains();
    ASSERT_EQ(g.size(), 341u);
    double top_small = 0, bottom_big = 1e9;
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g.species[i] == small) top_small = std::max(top_small, g.z[i] + g.radius[i]);
      if (g.species[i] == big) bottom_big = std::min(bottom_big, g.z[i] - g.radius[i]);
      EXPECT_TRUE(geo.contains(g.x[i], g.y[i]));
    }
    EXPECT_LE(top_small, bottom_big) << "periodic " << periodic;
  }
}

} // namespace
} // namespace ratchet::dem
