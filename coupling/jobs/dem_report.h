// SPDX-License-Identifier: MIT
#pragma once
// What `ratchet dem` writes: progress lines, particle snapshots with their XDMF index,
// checkpoints and the time series while the run goes; summary.json, pressure_profile.csv and
// the end-of-run table from its DemResult.

#include "coupling/dem_case.h"
#include "coupling/dem_run.h"
#include "coupling/io/hdf5_output.h"
#include "coupling/io/json.h"
#include "coupling/jobs/job.h"
#include "coupling/jobs/output_folder.h"

namespace ratchet {

class DemReporter : public DemRunHooks {
public:
  /// `definition`: the parameters that define the run, stored in each checkpoint.
  DemReporter(OutputFolder& out, const DemCase& c, std::string definition, bool quiet);

  void on_settling(double time, double kinetic_energy_per_grain) override;
  void on_progress(const dem::ProgressInfo& p) override;
  void on_snapshot(const dem::DemSystem& s, int index) override;
  void on_checkpoint(const dem::DemSystem& s, const dem::ShakingRun& run) override;
  void on_grains_lost(const dem::DemSystem& s, double cycle) override;

  void write_series(const dem::TimeSeries& series);
  /// Rebuild the XDMF index of the snapshots written before a resume.
  void recover_index(int written);
  /// summary.json (keys in docs/summary-json.md), pressure_profile.csv, the timing table.
  void write_results(const DemResult& r, Status status);
  double seconds() const { return seconds_; } ///< spent writing

private:
  OutputFolder& out_;
  const DemCase& case_;
  std::string definition_;
  bool quiet_;
  io::XdmfIndex xdmf_;
  double seconds_ = 0, last_settle_line_ = 0;
};

/// summary.json of a DEM run; `output_seconds`: wall seconds its reporter spent writing.
io::Json dem_summary(const DemResult& r, double output_seconds, Status status = Status::completed);

} // namespace ratchet
