// SPDX-License-Identifier: MIT
#pragma once
// What `ratchet continuum` writes for one frequency: fields (VTU + PVD) while the run goes,
// then time_series.csv, profile.csv and summary.json from its ContinuumResult; for a sweep,
// sweep.csv and the sweep's summary.json.

#include "coupling/continuum_case.h"
#include "coupling/continuum_run.h"
#include "coupling/io/json.h"
#include "coupling/jobs/output_folder.h"

#include <memory>
#include <string>
#include <vector>

namespace ratchet {

class ContinuumReporter {
public:
  /// Files go to `subfolder` of `out` ("" for the folder itself).
  ContinuumReporter(OutputFolder& out, std::string subfolder, const ContinuumCase& c, bool quiet);
  ~ContinuumReporter();
  /// The observer to give run_continuum: fields, the time series, progress lines.
  ContinuumObserver observer(double rpm);
  /// time_series.csv so far (also after a failure).
  void write_series();
  void write_results(const ContinuumResult& r);

private:
  std::string path(const std::string& name) const;
  OutputFolder& out_;
  std::string sub_;
  const ContinuumCase& case_;
  bool quiet_;
  std::string series_;
  class FieldWriter;
  std::unique_ptr<FieldWriter> fields_;
  double last_line_ = 0;
};

/// summary.json of one frequency (keys in docs/summary-json.md).
io::Json continuum_summary(const ContinuumResult& r, const ContinuumCase& c);

/// The frequency with the largest sigma_s (the first of equals).
std::size_t best_frequency(const std::vector<ContinuumResult>& results);

/// sweep.csv and the sweep's summary.json.
void write_sweep(OutputFolder& out, const std::vector<ContinuumResult>& results, double seconds);

} // namespace ratchet
