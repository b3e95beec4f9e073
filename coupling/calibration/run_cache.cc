// SPDX-License-Identifier: MIT
#include "coupling/calibration/run_cache.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace ratchet {

std::string run_key(const std::string& definition) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : definition) h = (h ^ c) * 1099511628211ULL;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

CachedRun inspect_cached_run(const std::filesystem::path& dir, double cycles) {
  CachedRun r;
  std::ifstream in(dir / "summary.json");
  if (in) {
    const auto j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("status") && j["status"].is_string() &&
        j["status"].get<std::string>() == "completed" && j.contains("cycles") &&
        j["cycles"].is_number()) {
      r.cycles = j["cycles"].get<double>();
      // A run stops at the step nearest to its last cycle: a step short counts as there.
      if (r.cycles >= cycles - 1e-3) {
        r.state = CachedRun::State::complete;
        return r;
      }
    }
  }
  if (std::filesystem::is_regular_file(dir / "checkpoint.bin"))
    r.state = CachedRun::State::resumable;
  return r;
}

} // namespace ratchet
