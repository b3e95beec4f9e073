// SPDX-License-Identifier: MIT
#pragma once
// `ratchet continuum`: the two-layer model at one frequency or over a frequency sweep.

#include "coupling/continuum_case.h"
#include "coupling/jobs/job.h"

namespace ratchet {

class ContinuumJob : public Job {
public:
  void declare(ParameterRegistry& r) override { case_.declare(r); }
  std::string prepare(const std::string& case_dir, bool resuming) override;
  std::string default_output_directory() const override { return case_.output.directory; }
  Status run(OutputFolder& out, const JobOptions& options) override;

private:
  ContinuumCase case_;
};

} // namespace ratchet
