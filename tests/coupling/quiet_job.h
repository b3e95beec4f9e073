// SPDX-License-Identifier: MIT
#pragma once
// Running a job from a test as the command line would, with its terminal output swallowed, and
// reading what it wrote.
#include "coupling/jobs/job.h"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <vector>

namespace ratchet::testing {

/// run_job with these --set overrides into `out` (--force --quiet); stdout and stderr are
/// captured and dropped. Returns the exit code.
inline int run_job_quietly(Job& job, const std::vector<std::string>& overrides,
                           const std::filesystem::path& out) {
  JobOptions o;
  o.overrides = overrides;
  o.output_dir = out.string();
  o.force = true;
  o.quiet = true;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = run_job(job, o);
  ::testing::internal::GetCapturedStdout();
  ::testing::internal::GetCapturedStderr();
  return code;
}

/// The whole of a file ("" if it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

} // namespace ratchet::testing
