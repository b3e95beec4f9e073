// SPDX-License-Identifier: MIT
#pragma once
// `ratchet continuum`: the two-layer model at one frequency or over a frequency sweep, with
// every output (time series, profiles, fields, summary).

#include "coupling/job_options.h"

#include <string>

namespace ratchet {

/// Exit codes: 0 success, 1 runtime or numerical failure, 2 usage or parameter error.
int run_continuum_job(const JobOptions& options);

/// The documented parameter file of `ratchet continuum`. Throws io::ParameterError.
std::string continuum_parameters(const JobOptions& options);

} // namespace ratchet
