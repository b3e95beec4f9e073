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
};

} // namespace ratchet
