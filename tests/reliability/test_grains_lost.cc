// SPDX-License-Identifier: MIT
// A DEM run that loses grains (a time step far too large for the contacts, elastic grains and
// violent shaking throw them out of the channel) exits 4 with a warning on stderr, and its
// summary.json says "grains lost" with the counts.
#include "tests/reliability/reliability_support.h"

#include <nlohmann/json.hpp>

namespace ratchet::reliability {
namespace {

TEST(GrainsLost, ExitFourWithAWarningAndTheCounts) {
  TempDir tmp("grains-lost");
  const fs::path cwd = tmp / "cwd", run = tmp / "run";
  fs::create_directories(cwd);
  std::vector<std::string> args = tiny_dem_args(run);
  args.insert(args.end(),
              {"--set", "integration/steps per collision=2", "--set", "contact/restitution=1",
               "--set", "shaking/frequency=400", "--set", "run/cycles=1"});
  const ProcessResult r = run_ratchet(args, {120, cwd});
  ASSERT_TRUE(r.exited()) << r.describe();
  EXPECT_EQ(r.exit_code, 4) << r.describe();
  EXPECT_NE(r.err.find("lost"), std::string::npos) << "no warning on stderr:\n" << r.describe();
  EXPECT_EQ(unprintable(r.err), "") << r.err;

  ASSERT_TRUE(fs::exists(run / "summary.json")) << r.describe();
  const auto summary = nlohmann::json::parse(read_file(run / "summary.json"));
  EXPECT_EQ(summary.value("status", ""), "grains lost") << summary.dump(2).substr(0, 600);
  ASSERT_TRUE(summary.contains("health")) << summary.dump(2).substr(0, 600);
  const double lost_small = summary["health"].value("lost_small", -1.0),
               lost_big = summary["health"].value("lost_big", -1.0);
  EXPECT_GT(lost_small + lost_big, 0);
  if (summary.contains("grains")) {
    EXPECT_EQ(summary["grains"].value("total", -1.0) + lost_small + lost_big, 100.0)
        << "grains in the channel and lost grains do not add up to the 100 of the case";
  }
}

} // namespace
} // namespace ratchet::reliability
