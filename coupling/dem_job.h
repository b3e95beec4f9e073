// SPDX-License-Identifier: MIT
#pragma once
// `ratchet dem`: read a case, build the initial state, shake, write every output.

#include "coupling/job_options.h"

#include <string>

namespace ratchet {

/// Exit codes: 0 success, 1 runtime or numerical failure, 2 usage or parameter error.
int run_dem_job(const JobOptions& options);

/// The documented parameter file of `ratchet dem`: defaults, then the case file and overrides
/// of the options applied. Throws io::ParameterError.
std::string dem_parameters(const JobOptions& options);

} // namespace ratchet
