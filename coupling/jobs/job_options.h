// SPDX-License-Identifier: MIT
#pragma once
// What the command line tells a job (`ratchet dem`, `ratchet continuum`).

#include <string>
#include <vector>

namespace ratchet {

struct JobOptions {
  std::string case_file;              ///< empty: the embedded default case
  std::vector<std::string> overrides; ///< "section/name=value"
  std::string output_dir;             ///< overrides output/directory
  bool resume = false;                ///< continue from the output folder's checkpoint (dem)
  bool force = false;                 ///< reuse an existing output folder
  bool quiet = false;                 ///< no progress lines
  bool validate_only = false;         ///< check the case, write nothing, run nothing
  /// False on the MPI ranks that only compute (a calibration's runs): they check the input
  /// as rank 0 does but write no output folder (Job::compute instead of Job::run).
  bool output_rank = true;
};

} // namespace ratchet
