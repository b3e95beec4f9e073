// SPDX-License-Identifier: MIT
// Input files are checked before anything runs: CSV states (seven finite numbers a line, one
// header, known diameters, grains at all), the bed a state file holds (inside the channel, off
// the walls and the floor, no pair overlapping beyond the tolerance, none doubled; against a
// brute-force oracle) and sidewall polylines (y increasing, finite, walls apart everywhere,
// found exactly and not at sample points). Every message names the file and the line.
#include "dem/initial_state.h"
#include "tests/dem/test_support.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace ratchet::dem {
namespace {

namespace fs = std::filesystem;

/// A file of its own for each test (ctest runs tests in parallel processes).
std::string write_file(const std::string& text, const std::string& suffix = ".csv") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "ratchet_input_" + info->name() + "_" +
                           std::to_string(::getpid()) + suffix;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// The message of the std::invalid_argument that f throws, or "" (with a failure) if none.
template <class F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---------------------------------------------------------------------------------------------
// CSV states

SpeciesParameters species(double size_ratio = 1.4) {
  SpeciesParameters sp;
  sp.size_ratio = size_ratio;
  return sp;
}

/// read_csv_grains of `text`: the error message, or "" if it reads.
std::string csv_error(const std::string& text, const SpeciesParameters& sp = species()) {
  const std::string path = write_file(text);
  GrainStore g;
  std::string message;
  try {
    read_csv_grains(g, sp, path);
  } catch (const std::invalid_argument& e) {
    message = e.what();
    EXPECT_TRUE(contains(message, path)) << message;
  }
  std::remove(path.c_str());
  return message;
}

TEST(CsvInput, EightColumnsOrTrailingJunkAreRejected) {
  for (const char* line :
       {"1 2 3 4 5 6 1 abc", "1,2,3,0,0,0,1,5", "1;2;3;0;0;0;1;", "1 2 3 0 0 0"}) {
    const std::string m = csv_error(std::string("x,y,z,vx,vy,vz,diameter\n") + line + "\n");
    EXPECT_TRUE(contains(m, "line 2")) << line << ": " << m;
    EXPECT_TRUE(contains(m, "expected 7")) << line << ": " << m;
  }
}

TEST(CsvInput, HeaderMayFollowLeadingComments) {
  const std::string path = write_file("# written by hand\n\n# columns:\nx, y, z, vx, vy, vz, d\n"
                                      "0, 0, 1, 0, 0, 0, 1\n# more\n1, 0, 1, 0, 0, 0, 1.4\n");
  GrainStore g;
  const std::vector<int> lines = read_csv_grains(g, species(), path);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(lines, (std::vector<int>{5, 7})); // the file line of each grain, for messages
  EXPECT_EQ(g.species[1], big);
  std::remove(path.c_str());
  // Only the first line that is neither empty nor a comment may be a header.
  EXPECT_TRUE(
      contains(csv_error("# c\nx,y,z,vx,vy,vz,d\n1,2,3,0,0,0,1\nx,y,z,vx,vy,vz,d\n"), "line 4"));
}

TEST(CsvInput, NonFiniteValuesAreRejectedNamingTheColumn) {
  const char* values[] = {"nan", "inf", "-inf", "1e999"};
  for (const char* v : values) {
    const std::string m = csv_error(std::string("1,2,3,") + v + ",0,0,1\n");
    EXPECT_TRUE(contains(m, "line 1")) << m;
    EXPECT_TRUE(contains(m, "column vx")) << m;
    EXPECT_TRUE(contains(m, std::string(v) + " is not a finite number")) << m;
  }
  EXPECT_TRUE(contains(csv_error("1,2,zz,0,0,0,1\n"), "column z = 'zz' is not a number"));
}

TEST(CsvInput, UnknownDiameterNamesValueAndChoices) {
  const std::string m = csv_error("1,2,3,0,0,0,1.2\n");
  EXPECT_TRUE(contains(m, "diameter 1.2 is neither 1 (small) nor grains/size ratio = 1.4")) << m;
}

TEST(CsvInput, FileWithoutGrainsIsRejected) {
  for (const char* text : {"", "# only a comment\n\n   \n", "x,y,z,vx,vy,vz,diameter\n# end\n"})
    EXPECT_TRUE(contains(csv_error(text), "holds no grains")) << "'" << text << "'";
}

TEST(CsvInput, SizeRatioOneCannotTellTheSpeciesApart) {
  SpeciesParameters sp = species(1.0);
  EXPECT_TRUE(contains(csv_error("1,2,3,0,0,0,1\n", sp), "grains/size ratio = 1"));
  sp.big_count = 0; // a bed of small grains only: nothing to tell apart
  EXPECT_EQ(csv_error("1,2,3,0,0,0,1\n", sp), "");
}

TEST(CsvInput, BinaryBytesAreEscapedAndLongValuesCut) {
  std::string junk = "1,2,3,0,0,0,1,\x01\x02\xff";
  junk += std::string(500, 'a');
  const std::string m = csv_error(junk + "\n");
  EXPECT_TRUE(contains(m, "\\x01\\x02\\xFF")) << m;
  EXPECT_TRUE(contains(m, "...")) << m;
  EXPECT_LT(m.size(), 400u) << m;
  for (unsigned char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(c);
}

TEST(CsvInput, DirectoryOrMissingFileIsNamed) {
  GrainStore g;
  const std::string dir = ::testing::TempDir();
  EXPECT_TRUE(contains(error_of([&] { read_csv_grains(g, species(), dir); }), "is a directory"));
  EXPECT_TRUE(contains(error_of([&] { read_csv_grains(g, species(), dir + "/no_such.csv"); }),
                       "does not exist"));
}

TEST(StateCounts, FileAndCaseMustAgree) {
  SpeciesParameters sp = species();
  sp.small_count = 2, sp.big_count = 1;
  GrainStore g;
  g.add(sp, small, 0, 1, 1);
  g.add(sp, big, 0, 3, 1);
  const StateOrigin origin{"bed.csv", {}};
  const std::string m = error_of([&] { check_grain_counts(g, sp, origin); });
  EXPECT_TRUE(contains(m, "holds 1 small and 1 big grains")) << m;
  EXPECT_TRUE(contains(m, "grains/small count = 2")) << m;
  EXPECT_TRUE(contains(m, "--set \"grains/small count=1\"")) << m;
  g.add(sp, small, 0, 5, 1);
  EXPECT_NO_THROW(check_grain_counts(g, sp, origin));
}

// ---------------------------------------------------------------------------------------------
// The bed of a state file

/// A straight channel: x in [-5, 5], y in [0, 20], walls 10 high.
ChannelGeometry box(bool periodic = false, double half_width = 5, double length = 20,
                    double height = 10) {
  return ChannelGeometry({{-half_width, 0.0}, {-half_width, length}},
                         {{half_width, 0.0}, {half_width, length}}, 1, height, periodic);
}

constexpr double kTolerance = 0.05;

std::string bed_error(const GrainStore& g, const ChannelGeometry& geometry,
                      const StateOrigin& origin = {"bed.csv", {}}) {
  try {
    check_bed(g, geometry, origin, kTolerance);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(BedCheck, RestingGrainsPassAndEmptyBedsDoNot) {
  const SpeciesParameters sp = species();
  GrainStore g;
  EXPECT_TRUE(contains(bed_error(g, box()), "holds no grains"));
  // Touching the floor, a wall and each other, overlapping by 1e-3 d: a settled bed.
  g.add(sp, small, -4.5, 10, 0.5);
  g.add(sp, small, -3.501, 10, 0.5);
  g.add(sp, big, 0, 10, 0.7);
  g.add(sp, big, 0, 10, 2.0986); // 1.3986 above: overlap 1e-3 of d = 1.4
  EXPECT_EQ(bed_error(g, box()), "");
}

TEST(BedCheck, GrainsOutsideTheChannelAreNamed) {
  const SpeciesParameters sp = species();
  struct Case {
    double x, y, z;
    const char* says;
  };
  // Tolerance 0.05: a small grain may reach 0.05 d_s into a wall or the floor.
  const Case cases[] = {{6, 10, 1, "outside the channel footprint"},
                        {0, -0.2, 1, "allowed y in [0, L_t = 20]"},
                        {4.56, 10, 1, "reaches 0.06 d_s into a wall"},
                        {0, 19.56, 1, "reaches 0.06 d_s into a wall"}, // the far end wall
                        {0, 10, 0.44, "reaches 0.06 d_s into the floor"},
                        {0, 10, 10.5, "above the walls (channel/wall height = 10)"}};
  for (const Case& c : cases) {
    GrainStore g;
    g.add(sp, small, 0, 5, 0.5);
    g.add(sp, small, c.x, c.y, c.z);
    const std::string m = bed_error(g, box(), {"bed.csv", {3, 7}});
    EXPECT_TRUE(contains(m, c.says)) << m;
    EXPECT_TRUE(contains(m, "initial state/file = bed.csv, line 7")) << m;
  }
  GrainStore g;
  g.add(sp, small, 4.54, 10, 0.46); // 0.04 into the wall and the floor: within the tolerance
  EXPECT_EQ(bed_error(g, box()), "");
  g.add(sp, small, 0, 5, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(contains(bed_error(g, box()), "grain 1 (row 1 of /position)"));
  EXPECT_TRUE(contains(bed_error(g, box()), "is not finite"));
}

TEST(BedCheck, OverlapBeyondTheToleranceAndCoincidentGrainsAreFound) {
  const SpeciesParameters sp = species();
  auto pair_at = [&](double distance) {
    GrainStore g;
    g.add(sp, small, 0, 10, 2);
    g.add(sp, big, 0, 10 + distance, 2);
    return bed_error(g, box(), {"bed.csv", {4, 9}});
  };
  // Mean diameter 1.2: overlap 0.04 (1.16 apart) passes, 0.06 (1.14 apart) does not.
  EXPECT_EQ(pair_at(1.2 - 0.04 * 1.2), "");
  const std::string m = pair_at(1.2 - 0.06 * 1.2);
  EXPECT_TRUE(contains(m, "line 4 and line 9")) << m;
  EXPECT_TRUE(contains(m, "overlap by 0.06 of their mean diameter")) << m;
  EXPECT_TRUE(contains(pair_at(0), "two grains at one place")) << pair_at(0);
}

TEST(BedCheck, OverlapAcrossThePeriodicSeamIsFound) {
  const SpeciesParameters sp = species();
  GrainStore g;
  g.add(sp, small, 0, 0.2, 2);
  g.add(sp, small, 0, 19.9, 2); // 0.3 apart through the seam
  EXPECT_TRUE(contains(bed_error(g, box(true)), "overlap by 0.7 of their mean diameter"))
      << bed_error(g, box(true));
}

// The cell grid against every pair: random beds of both species in a small box, half of them
// with a pair beyond the tolerance. The check must fail exactly when the oracle finds one.
TEST(BedCheck, AgreesWithTheBruteForceOracle) {
  const SpeciesParameters sp = species();
  const ChannelGeometry geometry = box(true, 8, 16, 20);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    GrainStore g;
    // 30 grains in about 16 x 16 x 12 d_s^3: a pair overlaps in roughly half the beds.
    for (int k = 0; k < 30; ++k) {
      const Species s = u(rng) < 0.3 ? big : small;
      const double r = 0.5 * sp.diameter(s);
      g.add(sp, s, -8 + r + u(rng) * (16 - 2 * r), u(rng) * 16, r + u(rng) * 12);
    }
    double worst = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::size_t j = i + 1; j < g.size(); ++j) {
        double dy = std::abs(g.y[i] - g.y[j]);
        dy = std::min(dy, 16 - dy);
        const double d = std::hypot(g.x[i] - g.x[j], dy, g.z[i] - g.z[j]);
        const double mean = g.radius[i] + g.radius[j];
        worst = std::max(worst, (mean - d) / mean);
      }
    const std::string m = bed_error(g, geometry);
    EXPECT_EQ(!m.empty(), worst > kTolerance) << "trial " << trial << ": " << m;
    rejected += !m.empty();
  }
  EXPECT_GT(rejected, 50); // both outcomes are exercised
  EXPECT_LT(rejected, 250);
}

TEST(BedCheck, HundredThousandGrainsCheckFast) {
  const SpeciesParameters sp = species();
  GrainStore g;
  // 20 x 100 x 50 grains on a cubic lattice 1.0005 d_s apart (no overlap).
  const double a = 1.0005;
  for (int k = 0; k < 50; ++k)
    for (int j = 0; j < 100; ++j)
      for (int i = 0; i < 20; ++i) g.add(sp, small, -10 + 0.51 + i * a, 0.51 + j * a, 0.5 + k * a);
  const ChannelGeometry geometry = box(false, 10.6, 101.5, 60);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(bed_error(g, geometry), "");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("check_bed of %zu grains: %.3f s\n", g.size(), seconds);
  // Typically 0.05 s; all pairs would take minutes. 2 s leaves room for a loaded CI machine.
  EXPECT_LT(seconds, 2.0);
}

// ---------------------------------------------------------------------------------------------
// Sidewall polylines

ChannelParameters polyline_channel(const std::string& path, int sections = 1) {
  ChannelParameters p;
  p.layout = "polyline file";
  p.sidewall_file = path;
  p.sections = sections;
  return p;
}

/// The error of building a channel from polyline file `text` (lines counted from 1).
std::string walls_error(const std::string& text) {
  const std::string path = write_file(text, ".txt");
  const std::string m = error_of([&] { ChannelGeometry g(polyline_channel(path)); });
  EXPECT_TRUE(contains(m, "channel/sidewall file = " + path)) << m;
  std::remove(path.c_str());
  return m;
}

TEST(PolylineInput, CrossingBetweenSamplePointsIsFound) {
  // The left wall juts out to x = 3 at y = 7, through the right wall at x = 2, between the
  // quarter-section points y = 5 and 10 at which the walls used to be compared. The width
  // falls linearly from 4 at y = 6 to -1 at y = 7: zero at y = 6.8.
  const std::string m = walls_error("left -2 0\n"
                                    "left -2 6\n"
                                    "left 3 7\n"
                                    "left -2 8\n"
                                    "left -2 20\n"
                                    "right 2 0\n"
                                    "right 2 20\n");
  EXPECT_TRUE(contains(m, "the sidewalls cross at y = 6.8")) << m;
  EXPECT_TRUE(contains(m, "left wall lines 2-3, right wall lines 6-7")) << m;
}

TEST(PolylineInput, TouchingWallsAndCrossingStepsAreFound) {
  // The left wall's corner touches the right wall at y = 7.
  EXPECT_TRUE(contains(walls_error("left -2 0\nleft -2 6\nleft 2 7\nleft -2 8\nleft -2 20\n"
                                   "right 2 0\nright 2 20\n"),
                       "touch at y = 7 (left wall line 3, right wall lines 6-7)"));
  // A step of the right wall at y = 10 runs through the left wall.
  EXPECT_TRUE(contains(walls_error("left -2 0\nleft -2 20\n"
                                   "right 2 0\nright 2 10\nright -3 10\nright -3 20\n"),
                       "cross at y = 10 (left wall lines 1-2, right wall lines 4-5)"));
  // Swapped walls meet the test at y = 0 already.
  EXPECT_TRUE(
      contains(walls_error("left 2 0\nleft 2 20\nright -2 0\nright -2 20\n"), "cross at y = 0"));
}

TEST(PolylineInput, WallsThatFoldBackOrRunBackAlongXAreRejected) {
  EXPECT_TRUE(contains(walls_error("left -2 0\nleft -2 10\nleft -3 8\nleft -3 20\n"
                                   "right 2 0\nright 2 20\n"),
                       "left sidewall folds back: y = 8 after y = 10 (left wall lines 2-3)"));
  EXPECT_TRUE(contains(walls_error("left -2 0\nleft -2 20\n"
                                   "right 2 0\nright 2 10\nright 4 10\nright 3 10\nright 3 20\n"),
                       "three points at y = 10 (right wall lines 4-6)"));
}

TEST(PolylineInput, MalformedLinesAreRejected) {
  const std::string walls = "left -2 0\nleft -2 20\nright 2 0\n";
  EXPECT_TRUE(contains(walls_error(walls + "right nan 20\n"), "line 4: x = nan is not a finite"));
  EXPECT_TRUE(contains(walls_error(walls + "right 2 inf\n"), "line 4: y = inf is not a finite"));
  EXPECT_TRUE(contains(walls_error(walls + "right 2 20 7\n"), "line 4: 'right 2 20 7' is not"));
  // Finite, but the width between them would overflow.
  EXPECT_TRUE(contains(walls_error("left -1e308 0\nleft -1e308 20\nright 2 0\nright 2 20\n"),
                       "(-1e+308, 0) (left wall line 1), outside the allowed range"));
  EXPECT_TRUE(contains(walls_error(walls + "middle 2 20\n"), "line 4"));
  EXPECT_TRUE(contains(walls_error(walls), "right sidewall has 1 point(s)"));
  // Walls ending at different y: both ends named.
  EXPECT_TRUE(contains(walls_error(walls + "right 2 19\n"), "left at y = 20, left wall line 2"));
  const std::string dir = ::testing::TempDir();
  EXPECT_TRUE(
      contains(error_of([&] { ChannelGeometry g(polyline_channel(dir)); }), "is a directory"));
}

TEST(PolylineInput, NonFiniteVerticesFromCodeAreRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(contains(error_of([&] {
                         ChannelGeometry g({{-2.0, 0.0}, {nan, 10.0}, {-2.0, 20.0}},
                                           {{2.0, 0.0}, {2.0, 20.0}}, 1, 10, false);
                       }),
                       "channel: the left sidewall has a non-finite point (left wall vertex 2)"));
}

// Steps (two points at one y) and every paper layout still build: the exact test finds no
// crossing where there is none.
TEST(PolylineInput, StepsAndThePaperLayoutsAreAccepted) {
  const std::string path = write_file("# two sections with steps back to the lower width\n"
                                      "left -1 0\nleft -3 10\nleft -1 10\nleft -3 20\n"
                                      "right 1 0\nright 3 10\nright 1 10\nright 3 20\n",
                                      ".txt");
  const ChannelGeometry stepped(polyline_channel(path, 2));
  EXPECT_DOUBLE_EQ(stepped.width(5), 4.0);
  std::remove(path.c_str());
  for (double alpha : {30.0, 45.0, 60.0, 75.0, 89.0})
    for (const char* layout : {"regular", "staggered"})
      for (bool periodic : {false, true})
        for (double offset : {0.0, 0.25, 0.5}) {
          ChannelParameters p;
          p.sections = 3, p.section_length = 12.5575, p.lower_width = 7;
          p.taper_angle_deg = alpha, p.layout = layout, p.periodic = periodic;
          p.offset = offset * p.section_length;
          EXPECT_NO_THROW(ChannelGeometry{p}) << alpha << " " << layout << " " << offset;
        }
}

} // namespace
} // namespace ratchet::dem
