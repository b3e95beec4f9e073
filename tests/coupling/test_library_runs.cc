// SPDX-License-Identifier: MIT
// Runs as library calls: several DEM and continuum runs in one process return their results
// as values and write no file; the job's files report exactly those values; --force removes
// only what Ratchet wrote.
#include "coupling/continuum_run.h"
#include "coupling/dem_run.h"
#include "coupling/io/json.h"
#include "coupling/io/parameter_file.h"
#include "coupling/jobs/continuum_job.h"
#include "coupling/jobs/dem_job.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

/// A small bed: one section, 60 + 20 grains, a short settling and 0.02 cycles of shaking.
DemCase small_dem_case(int seed) {
  DemCase c;
  io::ParameterFile file; // the case as a user would write it: every parameter checked
  c.declare(file);
  for (const std::string o : {"channel/sections=1", "grains/small count=60", "grains/big count=20",
                              "initial state/settle max time=2", "run/cycles=0.02",
                              "diagnostics/samples per cycle=200", "integration/threads=1"})
    file.apply_override(o);
  file.apply_override("initial state/seed=" + std::to_string(seed));
  return c;
}

/// A folder to run in: whatever a run writes by mistake into the working directory lands here.
struct InTempFolder {
  fs::path old = fs::current_path(), dir;
  explicit InTempFolder(const std::string& name)
      : dir(fs::path(::testing::TempDir()) / ("ratchet_library_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::current_path(dir);
  }
  ~InTempFolder() { fs::current_path(old); }
  bool empty() const { return fs::is_empty(dir); }
};

TEST(LibraryRuns, SeveralDemRunsInOneProcessWriteNoFiles) {
  InTempFolder here("dem");
  const DemResult a = run_dem(small_dem_case(1)), b = run_dem(small_dem_case(1)),
                  c = run_dem(small_dem_case(2));
  EXPECT_TRUE(here.empty()) << "a library run wrote files";
  EXPECT_EQ(a.small_grains, 60u);
  EXPECT_EQ(a.big_grains, 20u);
  // 0.02 cycles sampled 200 times a cycle: the start row and 4 samples.
  ASSERT_EQ(a.series.rows.size(), 5u);
  // The same seed reproduces bit for bit, another seed gives another bed.
  EXPECT_EQ(a.series.rows, b.series.rows);
  EXPECT_NE(a.series.rows, c.series.rows);
  EXPECT_EQ(a.final_value("sigma_s"), a.series.rows.back()[a.series.column("sigma_s")]);
  EXPECT_EQ(a.health.lost_small + a.health.lost_big, 0u);
}

ContinuumCase default_continuum_case() {
  ContinuumCase c;
  io::ParameterFile file;
  c.declare(file);
  file.apply_override("time/end time=3000");
  c.prepare("");
  return c;
}

TEST(LibraryRuns, ContinuumRunsInOneProcessMatchTheJobsSummary) {
  InTempFolder here("continuum");
  const ContinuumCase c = default_continuum_case();
  std::vector<ContinuumResult> runs;
  for (double rpm : {95.0, 105.0, 115.0}) runs.push_back(run_continuum(c, rpm));
  EXPECT_TRUE(here.empty()) << "a library run wrote files";
  for (const auto& r : runs) {
    EXPECT_TRUE(r.broken.empty());
    // A row at t = 0 and one per output interval (500) up to 3000.
    EXPECT_EQ(r.series.size(), 7u);
    EXPECT_EQ(r.series.back().diagnostics.segregation_index, r.final.segregation_index);
  }
  // The job at 105 rpm writes exactly the library's values (JSON keeps all 17 digits).
  ContinuumJob job;
  JobOptions o;
  o.overrides = {"time/end time=3000", "output/fields=false"};
  o.output_dir = (here.dir / "job").string();
  o.quiet = true;
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run_job(job, o), 0);
  ::testing::internal::GetCapturedStdout();
  const io::Json s = io::read_json((here.dir / "job" / "summary.json").string());
  EXPECT_EQ(s["segregation_index"].get<double>(), runs[1].final.segregation_index);
  EXPECT_EQ(s["steps"].get<long>(), runs[1].report.steps);
}

TEST(OutputFolder, ForceRemovesOnlyWhatRatchetWrote) {
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_force_manifest";
  fs::remove_all(dir);
  auto run = [&](std::vector<std::string> overrides) {
    ContinuumJob job;
    JobOptions o;
    o.overrides = std::move(overrides);
    o.overrides.push_back("time/end time=1000");
    o.output_dir = dir.string();
    o.force = true;
    o.quiet = true;
    ::testing::internal::CaptureStdout();
    const int code = run_job(job, o);
    ::testing::internal::GetCapturedStdout();
    return code;
  };
  ASSERT_EQ(run({}), 0); // with fields: fields.pvd, fields_*.vtu
  ASSERT_TRUE(fs::exists(dir / "fields.pvd"));
  std::ofstream(dir / "my_notes.txt") << "mine";
  fs::create_directories(dir / "particles");
  std::ofstream(dir / "particles" / "my_bed.csv") << "mine";
  std::ofstream(dir / "fields_99999.vtu") << "a user's file with a name like ours";
  ASSERT_EQ(run({"output/fields=false"}), 0);
  EXPECT_FALSE(fs::exists(dir / "fields.pvd")) << "a stale output of the earlier run survived";
  EXPECT_FALSE(fs::exists(dir / "fields_00000.vtu"));
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
  for (const char* mine : {"my_notes.txt", "particles/my_bed.csv", "fields_99999.vtu"})
    EXPECT_TRUE(fs::exists(dir / mine)) << "--force deleted the user's " << mine;
}

} // namespace
} // namespace ratchet
