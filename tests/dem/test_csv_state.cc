// SPDX-License-Identifier: MIT
// dem::read_csv_state: lines x, y, z, vx, vy, vz, diameter (channel frame, d_s units), a header
// line, '#' comments; species from the diameter (1 or grains/size ratio); malformed input is
// rejected with a message that names the file and the line.
#include "dem/initial_state.h"
#include "tests/dem/test_support.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace ratchet::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A file of its own for each test (ctest runs tests in parallel processes).
std::string write_file(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "ratchet_csv_" + info->name() + "_" +
                           std::to_string(::getpid()) + ".csv";
  std::ofstream(path) << text;
  return path;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v); // 17 digits: the double back exactly
  return buf;
}

TEST(CsvState, ReadsHeaderCommentsPositionsVelocitiesAndSpeciesExactly) {
  testing::Scene s;
  s.species.size_ratio = 1.4;
  s.species.density_ratio = 2.5;
  s.build_box();
  struct Row {
    double x, y, z, vx, vy, vz;
    Species s;
  };
  // Values that are not short decimals: they must come back bit for bit.
  const Row rows[] = {{0.1, 1.0 / 3.0, 2.0 / 7.0, -1e-3, 12.5, -0.0625, small},
                      {-3.75, 20.0 + 1e-13, 0.7, kPi, -kPi / 3, 1e-300, big},
                      {5.0, 30.0, 1.25, 0, 0, -2.5, small}};
  std::string text = "x,y,z,vx,vy,vz,diameter\n# a comment line\n\n";
  for (const auto& r : rows) {
    text += num(r.x) + "," + num(r.y) + "," + num(r.z) + "," + num(r.vx) + "," + num(r.vy) + "," +
            num(r.vz) + "," + (r.s == small ? std::string("1") : num(s.species.size_ratio));
    text += &r == &rows[1] ? "   # trailing comment\n" : "\n";
  }
  text += "# the end\n";
  const std::string path = write_file(text);
  read_csv_state(*s.system, s.species, path);
  const GrainStore& g = s.system->grains();
  ASSERT_EQ(g.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const Row& r = rows[i];
    EXPECT_EQ(g.x[i], r.x);
    EXPECT_EQ(g.y[i], r.y);
    EXPECT_EQ(g.z[i], r.z);
    EXPECT_EQ(g.vx[i], r.vx);
    EXPECT_EQ(g.vy[i], r.vy);
    EXPECT_EQ(g.vz[i], r.vz);
    EXPECT_EQ(g.wx[i], 0.0);
    EXPECT_EQ(g.wy[i], 0.0);
    EXPECT_EQ(g.wz[i], 0.0);
    EXPECT_EQ(g.species[i], r.s);
    // The species sets radius and mass: rho pi d^3/6 with rho = 1 or the density ratio.
    const double d = r.s == small ? 1.0 : 1.4, rho = r.s == small ? 1.0 : 2.5;
    EXPECT_EQ(g.radius[i], 0.5 * d);
    EXPECT_NEAR(g.mass[i], rho * kPi * d * d * d / 6, 1e-15 * rho * d * d * d);
    EXPECT_EQ(g.id[i], i);
  }
  std::remove(path.c_str());
}

TEST(CsvState, WhitespaceSeparatedColumnsAndCrLfLineEnds) {
  testing::Scene s;
  s.build_box();
  const std::string path = write_file("1 2 3 0.5 0.25 0.125 1.4\r\n"
                                      "-1\t2.5\t3\t0\t0\t0\t1\r\n");
  read_csv_state(*s.system, s.species, path);
  const GrainStore& g = s.system->grains();
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g.species[0], big);
  EXPECT_EQ(g.x[0], 1.0);
  EXPECT_EQ(g.vz[0], 0.125);
  EXPECT_EQ(g.species[1], small);
  EXPECT_EQ(g.x[1], -1.0);
  EXPECT_EQ(g.y[1], 2.5);
  std::remove(path.c_str());
}

/// Reads `text` and expects a std::invalid_argument whose message names the file and
/// `where` (e.g. "line 3"); returns the message.
std::string expect_rejected(const std::string& text, const std::string& where) {
  testing::Scene s;
  s.build_box();
  const std::string path = write_file(text);
  std::string message;
  try {
    read_csv_state(*s.system, s.species, path);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const std::invalid_argument& e) {
    message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(where), std::string::npos) << message;
  }
  std::remove(path.c_str());
  return message;
}

const char* kHeader = "x,y,z,vx,vy,vz,diameter\n";

TEST(CsvState, TooFewColumnsAreRejected) {
  expect_rejected(std::string(kHeader) + "1,2,3,0,0,0,1\n1,2,3,0,0,0\n", "line 3");
}

TEST(CsvState, NonNumbersAreRejected) {
  expect_rejected(std::string(kHeader) + "1,2,abc,0,0,0,1\n", "line 2");
  expect_rejected(std::string(kHeader) + "1,2,3,0,0,0,1\n# ok\n1,2,3,nan,0,0,1\n", "line 4");
  expect_rejected(std::string(kHeader) + "1,2,3,inf,0,0,1\n", "line 2");
  expect_rejected(std::string(kHeader) + "1,2,3,1e400,0,0,1\n", "line 2"); // out of range
  // A non-numeric line after the first is no header.
  expect_rejected(std::string(kHeader) + "1,2,3,0,0,0,1\nx,y,z,vx,vy,vz,diameter\n", "line 3");
}

TEST(CsvState, UnknownDiameterIsRejected) {
  // Neither 1 nor the size ratio 1.4: the message also gives the diameter found.
  const std::string m = expect_rejected(std::string(kHeader) + "1,2,3,0,0,0,1.2\n", "line 2");
  EXPECT_NE(m.find("1.2"), std::string::npos) << m;
}

TEST(CsvState, MissingFileIsRejected) {
  testing::Scene s;
  s.build_box();
  const std::string path = ::testing::TempDir() + "ratchet_csv_no_such_file.csv";
  try {
    read_csv_state(*s.system, s.species, path);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace ratchet::dem
