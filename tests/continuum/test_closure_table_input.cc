// SPDX-License-Identifier: MIT
// A closure table is checked when it is read, so that --validate rejects it: every value
// finite and within the range of the closure it tabulates, each column once, the file a file.
// Messages name the file, the line, the column and the value, without raw bytes.
#include "continuum/closures.h"

#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <unistd.h>

using namespace ratchet::continuum;

namespace {

/// The error of loading `text` as a closure table (its path must be in it), or "".
std::string load_error(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "ratchet_table_" + info->name() + "_" +
                           std::to_string(::getpid()) + ".csv";
  std::ofstream(path, std::ios::binary) << text;
  ClosureParameters p;
  p.source = "table", p.table_file = path;
  std::string message;
  try {
    p.load();
  } catch (const std::invalid_argument& e) {
    message = e.what();
    EXPECT_NE(message.find("closures/table file = " + path), std::string::npos) << message;
  }
  std::remove(path.c_str());
  return message;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ClosureTableInput, NonFiniteValuesAreRejectedNamingLineColumnAndValue) {
  for (const char* v : {"nan", "inf", "-inf", "1e999"}) {
    const std::string m = load_error(
        std::string("frequency, mobility_big, diffusion_small\n80, 1, 0.1\n90, 1, ") + v + "\n");
    EXPECT_TRUE(contains(m, "line 3: column diffusion_small: " + std::string(v) +
                                " is not a finite number"))
        << m;
  }
  EXPECT_TRUE(contains(load_error("frequency, mobility_big\nnan, 1\n"),
                       "line 2: column frequency: nan is not a finite number"));
}

TEST(ClosureTableInput, ValuesOutsideTheClosureRangesAreRejected) {
  // The ranges are those of the constant closures (closures/mobility big: [0, 1e6], ...).
  EXPECT_TRUE(contains(load_error("frequency, mobility_big\n80, 1\n# x\n100, -0.5\n"),
                       "line 4: column mobility_big: -0.5 is outside the allowed range [0, "
                       "1000000]"));
  EXPECT_TRUE(contains(load_error("frequency, earth_pressure\n80, 0\n"),
                       "line 2: column earth_pressure: 0 is outside the allowed range"));
  EXPECT_TRUE(contains(load_error("frequency, taper_angle, wall_force_big\n80, 95, 0.1\n"),
                       "column taper_angle: 95 is outside the allowed range [1, 89]"));
  EXPECT_TRUE(contains(load_error("frequency, wall_force_small\n-10, 0.1\n"),
                       "column frequency: -10 is outside"));
  EXPECT_TRUE(
      contains(load_error("frequency, small_overburden_rate\n80, 200\n"),
               "column small_overburden_rate: 200 is outside the allowed range [-100, 100]"));
  EXPECT_TRUE(contains(load_error("frequency, overburden_reference_thickness\n80, -1\n"),
                       "column overburden_reference_thickness: -1 is outside the allowed range"));
}

TEST(ClosureTableInput, RepeatedColumnIsRejected) {
  EXPECT_TRUE(contains(load_error("frequency, mobility_big, mobility_big\n80, 1, 2\n"),
                       "line 1: column 'mobility_big' appears twice"));
}

TEST(ClosureTableInput, EmptyFilesAndDirectoriesAreNamed) {
  EXPECT_TRUE(contains(load_error(""), "no header row"));
  EXPECT_TRUE(contains(load_error("# only a comment\n"), "no header row"));
  EXPECT_TRUE(contains(load_error("frequency, mobility_big\n"), "a header but no rows"));
  for (const std::string& path : {::testing::TempDir(), ::testing::TempDir() + "no_such.csv"}) {
    ClosureParameters p;
    p.source = "table", p.table_file = path;
    std::string m;
    try {
      p.load();
    } catch (const std::invalid_argument& e) {
      m = e.what();
    }
    EXPECT_TRUE(contains(m, path == ::testing::TempDir() ? "is a directory" : "does not exist"))
        << m;
  }
}

TEST(ClosureTableInput, BinaryBytesAreEscapedAndLongValuesCut) {
  std::string cell = "\x01\xfe";
  cell += std::string(300, '7');
  const std::string m = load_error("frequency, mobility_big\n80, " + cell + "\n");
  EXPECT_TRUE(contains(m, "column mobility_big: '\\x01\\xFE777")) << m;
  EXPECT_TRUE(contains(m, "...")) << m;
  EXPECT_LT(m.size(), 300u) << m;
  for (unsigned char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "raw byte " << int(c);
}

} // namespace
