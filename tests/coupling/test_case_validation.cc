// SPDX-License-Identifier: MIT
// The prepare stage, which --validate runs and which comes before the output folder is touched,
// catches bad input files and combinations: a state file that does not fit the case or the
// channel (csv and hdf5, read as the run reads them), no grains, an averaging window outside
// the run, a closure table with non-finite values, sidewalls that cross. Each gives exit code 2,
// one line naming the parameter, and no output folder; more threads than the machine has are
// clamped with a note.
#include "coupling/channel_mapping.h"
#include "coupling/dem_case.h"
#include "coupling/dem_run.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/parameter_file.h"
#include "coupling/jobs/continuum_job.h"
#include "coupling/jobs/dem_job.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <thread>
#include <unistd.h>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

/// A folder of its own for each test (ctest runs the tests in parallel processes).
fs::path test_folder() {
  const fs::path base =
      fs::path(::testing::TempDir()) /
      ("ratchet_case_validation_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
       std::to_string(::getpid()));
  fs::create_directories(base);
  return base;
}

struct Outcome {
  int code;
  std::string out, err;
  bool dir_exists;
};

/// Runs the job (a full run unless `validate`) into <test folder>/out.
Outcome run_job_with(Job& job, std::vector<std::string> overrides, bool validate,
                     const std::string& case_file = "") {
  const fs::path dir = test_folder() / "out";
  fs::remove_all(dir);
  JobOptions o;
  o.case_file = case_file;
  o.overrides = std::move(overrides);
  o.output_dir = dir.string();
  o.quiet = true;
  o.validate_only = validate;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = run_job(job, o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string out = ::testing::internal::GetCapturedStdout();
  return {code, out, err, fs::exists(dir)};
}

Outcome dem(std::vector<std::string> overrides, bool validate = false,
            const std::string& case_file = "") {
  DemJob job;
  return run_job_with(job, std::move(overrides), validate, case_file);
}

Outcome continuum(std::vector<std::string> overrides, bool validate = false) {
  ContinuumJob job;
  overrides.push_back("time/end time=3000"); // short, should a case get through
  return run_job_with(job, std::move(overrides), validate);
}

void expect_clear_error(const Outcome& o, std::initializer_list<std::string> words) {
  EXPECT_EQ(o.code, 2);
  EXPECT_FALSE(o.dir_exists) << "an output folder was written";
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_EQ(o.err.rfind("ratchet: parameter error: ", 0), 0u) << o.err;
  for (const auto& w : words)
    EXPECT_NE(o.err.find(w), std::string::npos) << "'" << w << "' missing in: " << o.err;
}

/// A run and --validate both stop at the same check.
void expect_rejected_before_writing(const std::vector<std::string>& overrides,
                                    std::initializer_list<std::string> words) {
  expect_clear_error(dem(overrides, true), words);
  expect_clear_error(dem(overrides, false), words);
}

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

/// Two small grains and a big one resting on the floor of the default channel, apart.
const char* kThreeGrains = "x,y,z,vx,vy,vz,diameter\n"
                           "0,3,0.5,0,0,0,1\n"
                           "0,6,0.5,0,0,0,1\n"
                           "0,9,0.7,0,0,0,1.4\n";

std::vector<std::string> state_case(const std::string& source, const std::string& file) {
  return {"initial state/source=" + source, "initial state/file=" + file,
          "grains/small count=2",           "grains/big count=1",
          "initial state/settle=false",     "run/cycles=0",
          "integration/threads=1"};
}

TEST(CaseValidation, CsvStateIsCheckedAgainstTheChannel) {
  const std::string good = write(test_folder() / "good.csv", kThreeGrains);
  EXPECT_EQ(dem(state_case("csv", good), true).code, 0) << dem(state_case("csv", good), true).err;
  // The third grain overlaps the second by half a diameter.
  const std::string overlapping = write(test_folder() / "overlapping.csv",
                                        "0,3,0.5,0,0,0,1\n0,6,0.5,0,0,0,1\n0,6.6,0.7,0,0,0,1.4\n");
  expect_rejected_before_writing(state_case("csv", overlapping),
                                 {"initial state/file = " + overlapping, "line 2 and line 3",
                                  "initial state/overlap tolerance = 0.05"});
  const std::string outside = write(test_folder() / "outside.csv",
                                    "0,3,0.5,0,0,0,1\n0,6,0.5,0,0,0,1\n30,9,0.7,0,0,0,1.4\n");
  expect_rejected_before_writing(state_case("csv", outside),
                                 {"line 3", "outside the channel footprint"});
  const std::string junk = write(test_folder() / "junk.csv", "1 2 3 4 5 6 1 abc\n");
  expect_rejected_before_writing(state_case("csv", junk), {"line 1", "expected 7"});
}

TEST(CaseValidation, StateFileCountsMustMatchTheCase) {
  const std::string file = write(test_folder() / "three.csv", kThreeGrains);
  auto overrides = state_case("csv", file);
  overrides.push_back("grains/small count=500");
  expect_rejected_before_writing(overrides,
                                 {"holds 2 small and 1 big grains", "grains/small count = 500",
                                  "--set \"grains/small count=2\""});
}

TEST(CaseValidation, Hdf5StateIsCheckedAgainstTheChannel) {
  dem::SpeciesParameters sp;
  dem::GrainStore g;
  g.add(sp, dem::small, 0, 3, 0.5);
  g.add(sp, dem::small, 0, 6, 0.5);
  g.add(sp, dem::big, 0, 9, 0.7);
  const std::string good = (test_folder() / "good.h5").string();
  io::write_snapshot(good, g, 0, 0);
  EXPECT_EQ(dem(state_case("hdf5", good), true).code, 0) << dem(state_case("hdf5", good), true).err;
  g.z[2] = 0.1; // 0.6 d_s into the floor
  const std::string sunk = (test_folder() / "sunk.h5").string();
  io::write_snapshot(sunk, g, 0, 0);
  expect_rejected_before_writing(
      state_case("hdf5", sunk),
      {"initial state/file = " + sunk, "grain 2 (row 2 of /position)", "into the floor"});
  // A checkpoint is no snapshot (binary, for --resume), and a directory is no file at all.
  const std::string binary =
      write(test_folder() / "checkpoint.bin", std::string("\x89RCK\x01\x00", 6));
  expect_rejected_before_writing(state_case("hdf5", binary),
                                 {"cannot be read as a Ratchet snapshot"});
  expect_rejected_before_writing(state_case("hdf5", test_folder().string()), {"is a directory"});
}

// The run reads the file as given, so from the working directory; prepare reads the same file.
TEST(CaseValidation, RelativeStatePathIsReadFromTheWorkingDirectoryAsAtRunTime) {
  const fs::path work = test_folder() / "work", cases = test_folder() / "cases";
  fs::create_directories(work), fs::create_directories(cases);
  write(work / "bed.csv", kThreeGrains);
  write(cases / "bed.csv", "this is not the state the run would read\n");
  const std::string case_file =
      write(cases / "case.prm", "# beside a decoy bed.csv\nsubsection output\n  set snapshots = "
                                "false\nend\n");
  const fs::path before = fs::current_path();
  fs::current_path(work);
  const Outcome validated = dem(state_case("csv", "bed.csv"), true, case_file);
  DemCase c;
  io::ParameterFile file;
  c.declare(file);
  for (const auto& o : state_case("csv", "bed.csv")) file.apply_override(o);
  DemRunHooks none;
  DemRun run(c, none);
  EXPECT_NO_THROW(run.prepare());
  const std::size_t grains = run.system().grains().size();
  fs::current_path(before);
  EXPECT_EQ(validated.code, 0) << validated.err;
  EXPECT_EQ(grains, 3u);
}

TEST(CaseValidation, NoGrainsAtAll) {
  expect_rejected_before_writing({"grains/small count=0", "grains/big count=0"},
                                 {"grains/small count + grains/big count = 0"});
}

TEST(CaseValidation, AveragingWindowMustLieInsideTheRun) {
  // The paper cases average from cycle 2100: a short trial run would get null window means.
  const std::string paper = std::string(RATCHET_SOURCE_DIR) + "/cases/paper/alpha60.prm";
  expect_clear_error(dem({"run/cycles=100"}, true, paper),
                     {"diagnostics/average from cycle = 2100", "run/cycles = 100",
                      "--set \"diagnostics/average from cycle=50\""});
  EXPECT_EQ(dem({}, true, paper).code, 0);
  expect_rejected_before_writing(
      {"run/cycles=3", "diagnostics/average from cycle=2", "diagnostics/average to cycle=1"},
      {"diagnostics/average to cycle = 1", "before diagnostics/average from cycle = 2"});
  expect_rejected_before_writing({"run/cycles=3", "diagnostics/average to cycle=5"},
                                 {"diagnostics/average to cycle = 5", "run/cycles = 3"});
  // 20 samples a cycle: a window of 0.01 cycles may fall between two samples.
  expect_rejected_before_writing(
      {"diagnostics/average from cycle=1", "diagnostics/average to cycle=1.01"},
      {"shorter than one sample interval", "0.05"});
  EXPECT_EQ(dem({"diagnostics/average from cycle=1", "diagnostics/average to cycle=2"}, true).code,
            0);
}

TEST(CaseValidation, ThreadsBeyondTheMachineAreClamped) {
  DemCase c;
  io::ParameterFile file;
  c.declare(file);
  file.apply_override("integration/threads=1024");
  ::testing::internal::CaptureStdout();
  c.prepare();
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_GE(c.integration.threads, 1);
  EXPECT_LE(c.integration.threads,
            static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
  EXPECT_NE(out.find("integration/threads = 1024"), std::string::npos) << out;
  EXPECT_NE(out.find("using " + std::to_string(c.integration.threads)), std::string::npos) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}

TEST(CaseValidation, ClosureTableWithNonFiniteValuesFailsValidation) {
  const std::string table =
      write(test_folder() / "closures.csv", "frequency, mobility_big\n80, 1\n120, nan\n");
  const std::vector<std::string> overrides{"closures/source=table", "closures/table file=" + table};
  for (bool validate : {true, false})
    expect_clear_error(continuum(overrides, validate),
                       {"closures/table file = " + table, "line 3", "column mobility_big",
                        "nan is not a finite number"});
  expect_clear_error(
      continuum({"closures/source=table", "closures/table file=" + test_folder().string()}, true),
      {"is a directory"});
}

/// Walls that cross between y = 5 and 10 of a 20 long channel, where points 1/4 section apart
/// would not see it.
std::string crossing_walls() {
  return write(test_folder() / "walls.txt", "left -2 0\nleft -2 6\nleft 3 7\nleft -2 8\n"
                                            "left -2 20\nright 2 0\nright 2 20\n");
}

TEST(CaseValidation, CrossingSidewallsAreAParameterErrorForBothModels) {
  const std::string walls = crossing_walls();
  const std::vector<std::string> overrides{"channel/layout=polyline file",
                                           "channel/sidewall file=" + walls, "channel/sections=1"};
  expect_rejected_before_writing(overrides,
                                 {"channel/sidewall file = " + walls, "cross at y = 6.8"});
  expect_clear_error(continuum(overrides, true), {"cross at y = 6.8"});
  dem::ChannelParameters channel;
  channel.layout = "polyline file", channel.sidewall_file = walls, channel.sections = 1;
  EXPECT_THROW(channel_profile(channel, "width resolved"), ParameterError);
}

} // namespace
} // namespace ratchet
