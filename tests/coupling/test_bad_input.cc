// SPDX-License-Identifier: MIT
// Every kind of bad input gets one clear error line naming parameter, value and allowed range,
// exit code 2, and leaves no output folder behind.
#include "coupling/jobs/dem_job.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code;
  std::string err;
  bool dir_exists;
};

Outcome run_with(const std::string& prm_text, std::vector<std::string> overrides = {},
                 std::string case_file = "") {
  // One folder per test: ctest runs the tests of this file in parallel processes, and a
  // shared case file was once overwritten by a neighbour between writing and reading it.
  const fs::path base =
      fs::path(::testing::TempDir()) /
      ("ratchet_bad_input_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(base);
  const fs::path dir = base / "out";
  fs::remove_all(dir);
  if (case_file.empty() && !prm_text.empty()) {
    case_file = (base / "case.prm").string();
    std::ofstream(case_file) << prm_text;
  }
  JobOptions o;
  o.case_file = case_file;
  o.overrides = std::move(overrides);
  o.output_dir = dir.string();
  o.quiet = true;
  DemJob job;
  ::testing::internal::CaptureStderr();
  const int code = run_job(job, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  return {code, err, fs::exists(dir)};
}

void expect_clear_error(const Outcome& o, std::initializer_list<const char*> words) {
  EXPECT_EQ(o.code, 2);
  EXPECT_FALSE(o.dir_exists) << "an output folder was left behind";
  // One line, naming what is wrong.
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  for (const char* w : words)
    EXPECT_NE(o.err.find(w), std::string::npos) << "'" << w << "' missing in: " << o.err;
}

// deal.II reads "include" and "INCLUDE"; a file that includes itself in either spelling is an
// error naming it, not a stack overflow.
TEST(BadInput, CaseFileIncludingItself) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_include_self";
  fs::create_directories(dir);
  for (const char* word : {"include", "INCLUDE"}) {
    const fs::path file = dir / (std::string(word) + ".prm");
    std::ofstream(file) << "# a loop\n" << word << " " << file.string() << "\n";
    io::ParameterFile prm;
    DemCase c;
    c.declare(prm);
    try {
      prm.parse_file(file.string());
      ADD_FAILURE() << word << ": accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("includes itself"), std::string::npos) << e.what();
    }
  }
  fs::remove_all(dir);
}

TEST(BadInput, UnknownKey) {
  expect_clear_error(run_with("subsection channel\n  set sectoins = 3\nend\n"), {"sectoins"});
}

TEST(BadInput, UnknownSubsection) {
  expect_clear_error(run_with("subsection chanel\n  set sections = 3\nend\n"), {"chanel"});
}

TEST(BadInput, ValueOutOfRange) {
  expect_clear_error(run_with("subsection contact\n  set restitution = 1.5\nend\n"),
                     {"contact/restitution", "1.5", "[0.01, 1]"});
}

TEST(BadInput, NonNumericValue) {
  expect_clear_error(run_with("subsection channel\n  set sections = five\nend\n"),
                     {"channel/sections", "five", "[1, 1000]"});
}

TEST(BadInput, NonIntegerCount) {
  expect_clear_error(run_with("", {"grains/small count=12.5"}), {"grains/small count", "12.5"});
}

TEST(BadInput, BadOverrideFromCommandLine) {
  expect_clear_error(run_with("", {"shaking/frequency=-3"}),
                     {"shaking/frequency", "-3", "[0, 10000]"});
  expect_clear_error(run_with("", {"shaking/frequncy=100"}), {"frequncy"});
}

TEST(BadInput, GrainsThatCannotFit) {
  expect_clear_error(run_with("", {"channel/lower width=1.2"}),
                     {"grains/size ratio", "1.4", "1.2"});
}

TEST(BadInput, WallHeightBelowTheBed) {
  expect_clear_error(run_with("", {"channel/wall height=1"}), {"channel/wall height", "1"});
}

TEST(BadInput, StaggerOffsetTooLarge) {
  expect_clear_error(run_with("", {"channel/layout=staggered", "channel/offset=10"}),
                     {"channel/offset", "10"});
}

TEST(BadInput, MissingFiles) {
  expect_clear_error(run_with("", {}, "/nonexistent/case.prm"), {"/nonexistent/case.prm"});
  expect_clear_error(run_with("", {"initial state/source=csv", "initial state/file=/no/such.csv"}),
                     {"initial state/file", "/no/such.csv"});
  expect_clear_error(
      run_with("", {"channel/layout=polyline file", "channel/sidewall file=/no/walls.txt"}),
      {"channel/sidewall file", "/no/walls.txt"});
}

TEST(BadInput, ResumeWithoutCheckpoint) {
  JobOptions o;
  o.resume = true;
  o.output_dir = (fs::path(::testing::TempDir()) / "ratchet_no_such_run").string();
  DemJob job;
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run_job(job, o), 2);
  EXPECT_NE(::testing::internal::GetCapturedStderr().find("checkpoint"), std::string::npos);
}

} // namespace
} // namespace ratchet
