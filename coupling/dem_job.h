// SPDX-License-Identifier: MIT
#pragma once
// `ratchet dem`: read a case, build the initial state, shake, write every output.

#include <string>
#include <vector>

namespace ratchet {

struct DemJobOptions {
  std::string case_file;              ///< empty: the embedded default case
  std::vector<std::string> overrides; ///< "section/name=value"
  std::string output_dir;             ///< overrides output/directory
  bool resume = false;                ///< continue from the output folder's checkpoint
  bool force = false;                 ///< reuse an existing output folder
  bool quiet = false;                 ///< no progress lines
  bool validate_only = false;         ///< check the case, write nothing, run nothing
};

/// Exit codes: 0 success, 1 runtime or numerical failure, 2 usage or parameter error.
int run_dem_job(const DemJobOptions& options);

/// The documented parameter file of `ratchet dem`: defaults, then the case file and overrides
/// of the options applied. Throws io::ParameterError.
std::string dem_parameters(const DemJobOptions& options);

} // namespace ratchet
