// SPDX-License-Identifier: MIT
#include "coupling/jobs/cached_dem_run.h"

#include "coupling/base/wall_clock.h"
#include "coupling/calibration/run_cache.h"
#include "coupling/io/json.h"
#include "coupling/jobs/dem_job.h"

#include <cstdio>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace ratchet {

namespace fs = std::filesystem;

namespace {

/// Sends the process's stdout and stderr to a file while it lives: a cached run's own lines
/// go to the log in its folder, the caller's progress stays on the terminal.
class OutputToFile {
public:
  explicit OutputToFile(const fs::path& path) {
    std::fflush(stdout);
    std::fflush(stderr);
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd < 0) return; // the run then writes to the terminal, which loses nothing
    for (int k = 0; k < 2; ++k) {
      saved_[k] = dup(kStreams[k]);
      if (saved_[k] >= 0) dup2(fd, kStreams[k]);
    }
    close(fd);
  }
  ~OutputToFile() {
    std::fflush(stdout);
    std::fflush(stderr);
    for (int k = 0; k < 2; ++k)
      if (saved_[k] >= 0) {
        dup2(saved_[k], kStreams[k]);
        close(saved_[k]);
      }
  }
  OutputToFile(const OutputToFile&) = delete;
  OutputToFile& operator=(const OutputToFile&) = delete;

private:
  static constexpr int kStreams[2] = {STDOUT_FILENO, STDERR_FILENO};
  int saved_[2] = {-1, -1};
};

/// The warnings (settling not converged, ...) and the wall time a finished run's
/// summary.json records.
void read_run_summary(CachedDemRun& r) {
  try {
    const io::Json j = io::read_json((r.dir / "summary.json").string());
    if (j.contains("warnings") && j["warnings"].is_array())
      for (const auto& x : j["warnings"])
        if (x.is_string()) r.warnings.push_back(x.get<std::string>());
    if (j.contains("wall_seconds") && j["wall_seconds"].contains("total") &&
        j["wall_seconds"]["total"].is_number())
      r.recorded_seconds = j["wall_seconds"]["total"].get<double>();
  } catch (const std::exception&) {
  }
}

} // namespace

CachedDemRun locate_cached_dem(const std::vector<std::string>& overrides,
                               const std::string& cache_directory) {
  JobOptions o;
  o.overrides = overrides;
  DemJob probe;
  CachedDemRun r;
  r.key = run_key(checked_definition(probe, o));
  r.dir = fs::path(cache_directory) / ("run-" + r.key);
  return r;
}

double cycles_to_run(const std::vector<std::string>& overrides, const std::string& cache_directory,
                     double cycles) {
  const CachedRun cached =
      inspect_cached_run(locate_cached_dem(overrides, cache_directory).dir, cycles);
  switch (cached.state) {
  case CachedRun::State::complete:
    return 0;
  case CachedRun::State::resumable:
    return cached.cycles > 0 ? cycles - cached.cycles : cycles;
  case CachedRun::State::missing:
    break;
  }
  return cycles;
}

CachedDemRun run_cached_dem(const std::vector<std::string>& overrides,
                            const std::string& cache_directory, double cycles, bool cached_only,
                            const std::string& label) {
  CachedDemRun r = locate_cached_dem(overrides, cache_directory);
  const CachedRun cached = inspect_cached_run(r.dir, cycles);
  const double t0 = wall_now();
  if (cached.state != CachedRun::State::complete) {
    if (cached_only)
      throw std::runtime_error("the " + label + " is missing from " + r.dir.string() +
                               " after the rank that ran it finished");
    fs::create_directories(r.dir);
    JobOptions fresh;
    fresh.overrides = overrides;
    fresh.output_dir = r.dir.string();
    fresh.force = true;
    fresh.quiet = true; // its progress lines would only fill the log
    auto run = [&](const JobOptions& options) {
      OutputToFile log(r.dir / "log.txt");
      DemJob job;
      return run_job(job, options);
    };
    bool extended = false;
    int rc = 0;
    if (cached.state == CachedRun::State::resumable) {
      JobOptions resume = fresh;
      char text[40];
      std::snprintf(text, sizeof text, "run/cycles=%.17g", cycles);
      resume.overrides = {text};
      resume.force = false;
      resume.resume = true;
      rc = run(resume);
      extended = rc == 0;
    }
    // No checkpoint, or one this run cannot continue from (an older format, a killed longer
    // run): run it afresh.
    if (!extended) rc = run(fresh);
    if (rc != 0)
      throw std::runtime_error("the " + label + " failed (exit code " + std::to_string(rc) +
                               "): see " + (r.dir / "log.txt").string() + " and " +
                               (r.dir / "summary.json").string());
    r.source = extended ? "extended" : "ran";
    // An extension runs from the previous end (a killed run's checkpoint: less, not counted).
    r.cycles_run = extended ? cycles - cached.cycles : cycles;
  } else {
    r.source = "cached";
  }
  r.seconds = wall_now() - t0;
  read_run_summary(r);
  return r;
}

} // namespace ratchet
