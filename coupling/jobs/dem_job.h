// SPDX-License-Identifier: MIT
#pragma once
// `ratchet dem`: a DemRun of the case, reported into the output folder.

#include "coupling/dem_case.h"
#include "coupling/dem_run.h"
#include "coupling/jobs/job.h"

#include <memory>
#include <optional>

namespace ratchet {

class DemJob : public Job {
public:
  DemJob();
  ~DemJob() override;
  void declare(ParameterRegistry& r) override { case_.declare(r); }
  std::string prepare(const std::string& case_dir, bool resuming) override;
  std::string default_output_directory() const override { return case_.output.directory; }
  bool resumable() const override { return true; }
  std::vector<std::string> resume_changeable() const override;
  void check_resume(const std::filesystem::path& dir) override;
  Status run(OutputFolder& out, const JobOptions& options) override;
  void write_failure(OutputFolder& out, io::Json& summary) override;

private:
  DemCase case_;
  std::unique_ptr<DemRun> run_;
  std::unique_ptr<class DemReporter> reporter_;
  std::optional<dem::Checkpoint> checkpoint_; ///< read and checked by check_resume
};

} // namespace ratchet
