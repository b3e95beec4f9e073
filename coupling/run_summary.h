// SPDX-License-Identifier: MIT
#pragma once
// The end of a DEM run: summary.json, pressure_profile.csv and the end-of-run timing table.

#include "coupling/io/dem_case.h"
#include "dem/initial_state.h"
#include "dem/run.h"

#include <string>

namespace ratchet {

struct RunFacts {
  double total_seconds = 0, settle_seconds = 0, output_seconds = 0;
  bool resumed = false;
  dem::SettleResult settled;
  dem::FillHeight fill;
};

void write_run_summary(const std::string& output_dir, const io::DemCase& c,
                       const dem::DemSystem& system, const dem::ShakingRun& run, const RunFacts& f);

} // namespace ratchet
