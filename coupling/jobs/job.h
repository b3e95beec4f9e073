// SPDX-License-Identifier: MIT
#pragma once
// The scaffold every subcommand runs on: parse the case and its --set overrides, validate,
// apply the output-folder policy, record parameters.prm, run, write the summary, and map the
// outcome to one status vocabulary and its exit code (docs/summary-json.md):
//   completed         0  the run finished and every check holds
//   failed            1  runtime or numerical failure (the summary names the error)
//   parameter error   2  invalid input or usage; nothing is written
//   invariant broken  3  the run finished but broke an invariant; results written, not to trust
//   grains lost       4  grains left the channel; the run stopped there, results written

#include "coupling/base/parameter_registry.h"
#include "coupling/io/json.h"
#include "coupling/io/parameter_file.h"
#include "coupling/jobs/job_options.h"
#include "coupling/jobs/output_folder.h"

#include <exception>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ratchet {

enum class Status { completed, failed, parameter_error, invariant_broken, grains_lost };
const char* status_name(Status s);
int exit_code(Status s);

class Job {
public:
  virtual ~Job() = default;
  /// Declare every parameter of the job (bound to the job's case).
  virtual void declare(ParameterRegistry& r) = 0;
  /// Cross-parameter checks and preparation after parsing (`case_dir`: the case file's folder,
  /// for relative paths; `resuming`: the state comes from a checkpoint). Returns a one-line
  /// description for --validate. Throws ParameterError.
  virtual std::string prepare(const std::string& case_dir, bool resuming) = 0;
  /// output/directory of the case, used without --output-dir.
  virtual std::string default_output_directory() const = 0;
  /// Whether --resume applies (a checkpointed run).
  virtual bool resumable() const { return false; }
  /// Parameters that --set may change on --resume (e.g. run/cycles to extend a run); every
  /// other parameter defines the run and must match its checkpoint.
  virtual std::vector<std::string> resume_changeable() const { return {}; }
  /// --resume: read and check the checkpoint in `dir` against definition() before anything
  /// is written (and keep it for run). Throws ParameterError naming what is wrong.
  virtual void check_resume(const std::filesystem::path& /*dir*/) {}
  /// The output folder `dir` (not yet opened): a job whose input lives in a folder refuses to
  /// write into it. Throws ParameterError.
  virtual void check_output_directory(const std::filesystem::path& /*dir*/) const {}
  /// Run and write the results into `out`. Throws on a runtime failure.
  virtual Status run(OutputFolder& out, const JobOptions& options) = 0;
  /// Every rank's outcome of input checks and folder preparation (0 or an exit code), so that
  /// all ranks of a job spread over MPI go on or stop together: returns the worst of them.
  /// One process: `code` itself.
  virtual int agree(int code) { return code; }
  /// On a rank that writes nothing (JobOptions::output_rank false): take part in the work of
  /// a job spread over MPI ranks. Only such jobs override it.
  virtual Status compute(const JobOptions& /*options*/) { return Status::failed; }
  /// After a runtime failure: write what helps to understand it (failed state, partial
  /// series) and add to the summary, which the scaffold writes.
  virtual void write_failure(OutputFolder& /*out*/, io::Json& /*summary*/) {}

  /// The parameters that define the run, one "section/name = value" a line (all but
  /// resume_changeable() and output/directory): stored in checkpoints, compared on resume.
  const std::string& definition() const { return definition_; }
  void set_definition(std::string d) { definition_ = std::move(d); }

private:
  std::string definition_;
};

/// Everything between the command line and the job: returns the exit code.
int run_job(Job& job, const JobOptions& options);

/// A definition's "section/name = value" lines as name -> value.
std::map<std::string, std::string> definition_values(const std::string& definition);

/// Parse and check a job's case as run_job would (declare, case file, --set, prepare) without
/// writing anything, and return its definition(): for a job run from inside another (the
/// calibration's short runs) that must know a run's identity before running it. Throws
/// ParameterError.
std::string checked_definition(Job& job, const JobOptions& options);

/// The documented parameter file: defaults, then the case file and --set overrides applied.
std::string job_parameters(Job& job, const JobOptions& options);

} // namespace ratchet
