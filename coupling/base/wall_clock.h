// SPDX-License-Identifier: MIT
#pragma once
// Wall-clock time for timings, progress lines and ETAs.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

namespace ratchet {

/// Seconds on a monotonic clock (differences only).
inline double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Seconds as hh:mm:ss (negative or non-finite as 00:00:00).
inline std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) s = 0;
  char b[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(b, sizeof b, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

} // namespace ratchet
