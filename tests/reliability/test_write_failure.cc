// SPDX-License-Identifier: MIT
// Write failures: a run under `ulimit -f N` (in sh -c, which leaves SIGXFSZ at its default)
// whose files outgrow the limit mid-run exits 1 with a message, never by a signal; the last
// good checkpoint stays loadable (a later --resume without the limit completes, with the
// results of an uninterrupted run) and no temporary file is left or counted as a result.
#include "tests/reliability/reliability_support.h"

namespace ratchet::reliability {
namespace {

/// The tiny case with 2000 time-series rows per cycle: the series, and with it the checkpoint,
/// grows steadily through the run.
std::vector<std::string> growing_run(const fs::path& dir, const std::string& cycles = "") {
  std::vector<std::string> a = tiny_dem_args(dir);
  a.insert(a.end(), {"--set", "diagnostics/samples per cycle=2000"});
  if (!cycles.empty()) a.insert(a.end(), {"--set", "run/cycles=" + cycles});
  return a;
}

std::uintmax_t largest_file(const fs::path& dir) {
  std::uintmax_t m = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m = std::max(m, e.file_size());
  return m;
}

std::string temporaries_in(const fs::path& dir) {
  std::string found;
  if (!fs::exists(dir)) return found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos)
      found += "  " + fs::relative(e.path(), dir).string() + "\n";
  return found;
}

/// `ratchet args` under `ulimit -f blocks` (512-byte blocks in sh).
ProcessResult run_limited(std::uintmax_t blocks, const std::vector<std::string>& args,
                          const fs::path& cwd) {
  std::vector<std::string> argv{
      "/bin/sh", "-c", "ulimit -f " + std::to_string(blocks) + " && exec \"$0\" \"$@\"", kExe};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv, {120, cwd});
}

void expect_clean_failure(const ProcessResult& r, const fs::path& dir) {
  ASSERT_TRUE(r.exited()) << "a write failure must not end the run by a signal (SIGXFSZ is "
                          << SIGXFSZ << "):\n"
                          << r.describe();
  EXPECT_EQ(r.exit_code, 1) << r.describe();
  EXPECT_NE(r.err.find("ratchet: "), std::string::npos) << "no error message:\n" << r.describe();
  EXPECT_EQ(unprintable(r.err), "") << r.err;
  EXPECT_EQ(temporaries_in(dir), "") << "temporary files left behind";
  if (fs::exists(dir / ".ratchet-manifest")) {
    EXPECT_EQ(read_file(dir / ".ratchet-manifest").find(".tmp"), std::string::npos)
        << "a temporary file is recorded as a result:\n"
        << read_file(dir / ".ratchet-manifest");
  }
  if (fs::exists(dir / "summary.json")) {
    EXPECT_EQ(read_file(dir / "summary.json").find("\"completed\""), std::string::npos)
        << "a failed run's summary says completed";
  }
}

TEST(WriteFailure, FileSizeLimitMidRunLeavesAResumableCheckpoint) {
  TempDir tmp("write-failure");
  const fs::path cwd = tmp / "cwd", ref = tmp / "reference", early = tmp / "early",
                 run = tmp / "limited";
  fs::create_directories(cwd);

  // The sizes an uninterrupted run reaches after two checkpoints and at its end; the limit
  // lies between, so the first checkpoints are written and a later write fails.
  const ProcessResult full = run_ratchet(growing_run(ref), {120, cwd});
  ASSERT_TRUE(full.exited() && full.exit_code == 0) << full.describe();
  const ProcessResult part = run_ratchet(growing_run(early, "0.04"), {120, cwd});
  ASSERT_TRUE(part.exited() && part.exit_code == 0) << part.describe();
  const std::uintmax_t small = largest_file(early), large = largest_file(ref);
  ASSERT_GT(large, small + 8192) << "the run's files do not grow enough for this test";
  const std::uintmax_t blocks = (small + large) / 2 / 512;
  std::printf("[ limit    ] largest file %ju bytes after 0.04 cycles, %ju at the end: "
              "ulimit -f %ju (%ju bytes)\n",
              small, large, blocks, blocks * 512);

  const ProcessResult r = run_limited(blocks, growing_run(run), cwd);
  expect_clean_failure(r, run);
  ASSERT_TRUE(fs::exists(run / "checkpoint.bin")) << "no checkpoint was kept";

  const ProcessResult resumed =
      run_ratchet({"dem", "--resume", "--output-dir", run.string(), "--quiet"}, {120, cwd});
  ASSERT_TRUE(resumed.exited()) << resumed.describe();
  ASSERT_EQ(resumed.exit_code, 0) << "the last checkpoint does not resume:\n" << resumed.describe();
  EXPECT_EQ(read_file(run / "time_series.csv"), read_file(ref / "time_series.csv"))
      << "the resumed run's series differs from the uninterrupted run's";
  EXPECT_EQ(temporaries_in(run), "") << "temporary files left after the resumed run";
}

TEST(WriteFailure, NoRoomForTheFirstFileExitsOne) {
  TempDir tmp("write-failure-start");
  const fs::path cwd = tmp / "cwd", run = tmp / "limited";
  fs::create_directories(cwd);
  // 2 KiB: less than parameters.prm, the first file a run writes.
  const ProcessResult r = run_limited(4, tiny_dem_args(run), cwd);
  expect_clean_failure(r, run);
}

} // namespace
} // namespace ratchet::reliability
