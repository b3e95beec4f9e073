// SPDX-License-Identifier: MIT
#pragma once
// A made-up calibration folder for the predict and verify tests: closures.csv and
// calibration.csv with errors of 5 %, closures rising with the drive as measured.
#include <filesystem>
#include <fstream>
#include <vector>

namespace ratchet::testing {

/// Writes the folder's tables; returns the path of closures.csv.
inline std::filesystem::path write_calibration(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::vector<double> rpm{90, 95, 100, 105, 110, 115, 120};
  std::ofstream t(dir / "closures.csv"), e(dir / "calibration.csv");
  t << "frequency,wall_force_big,wall_force_small,mobility_big,mobility_small,diffusion_big,"
       "diffusion_small,pressure_factor\n";
  e << "frequency,wall_force_big_error,wall_force_small_error,mobility_big_error,"
       "mobility_small_error,diffusion_big_error,diffusion_small_error,pressure_factor_error\n";
  for (double n : rpm) {
    const double g = (n - 80) / 40;
    const double v[7] = {0.02 * g, 0.012 * g, 1.0 * g, 0.5 * g * g, 0.02, 0.02, 0.9};
    t << n;
    e << n;
    for (double x : v) t << "," << x, e << "," << 0.05 * x;
    t << "\n", e << "\n";
  }
  return dir / "closures.csv";
}

} // namespace ratchet::testing
