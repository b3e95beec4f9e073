// SPDX-License-Identifier: MIT
#include "coupling/jobs/job.h"

#include "coupling/io/json.h"

#include <cstdio>
#include <filesystem>

namespace ratchet {

namespace fs = std::filesystem;

const char* status_name(Status s) {
  switch (s) {
  case Status::completed:
    return "completed";
  case Status::failed:
    return "failed";
  case Status::parameter_error:
    return "parameter error";
  case Status::invariant_broken:
    return "invariant broken";
  }
  return "failed";
}

int exit_code(Status s) {
  switch (s) {
  case Status::completed:
    return 0;
  case Status::failed:
    return 1;
  case Status::parameter_error:
    return 2;
  case Status::invariant_broken:
    return 3;
  }
  return 1;
}

namespace {

void parse(io::ParameterFile& file, const JobOptions& opt) {
  if (!opt.case_file.empty()) file.parse_file(opt.case_file);
  for (const auto& o : opt.overrides) file.apply_override(o);
}

/// Parse, validate and decide the output folder; nothing is written. Throws ParameterError.
fs::path settle_input(Job& job, io::ParameterFile& file, const JobOptions& opt) {
  fs::path dir;
  std::string case_dir;
  if (opt.resume) {
    if (!job.resumable()) throw ParameterError("--resume: this command has no checkpoints");
    if (opt.output_dir.empty())
      throw ParameterError("--resume needs --output-dir DIR of the run to continue");
    dir = opt.output_dir;
    if (!fs::exists(dir / "checkpoint.bin"))
      throw ParameterError("--resume: " + (dir / "checkpoint.bin").string() + " does not exist");
    file.parse_file((dir / "parameters.prm").string()); // the run's own parameters
    if (!opt.case_file.empty() || !opt.overrides.empty())
      std::printf("note: --resume uses %s; the case file and --set are ignored\n",
                  (dir / "parameters.prm").c_str());
  } else {
    parse(file, opt);
    if (!opt.case_file.empty()) case_dir = fs::path(opt.case_file).parent_path().string();
  }
  const std::string description = job.prepare(case_dir);
  if (!opt.resume)
    dir = opt.output_dir.empty() ? fs::path(job.default_output_directory())
                                 : fs::path(opt.output_dir);
  if (opt.validate_only) {
    std::printf("%s: valid (%s)\n", opt.case_file.empty() ? "default case" : opt.case_file.c_str(),
                description.c_str());
    return {};
  }
  if (!opt.resume && fs::exists(dir) && !fs::is_empty(dir) && !opt.force)
    throw ParameterError("output directory " + dir.string() +
                         " exists and is not empty (use --force to overwrite" +
                         (job.resumable() ? ", --resume to continue)" : ")"));
  return dir;
}

} // namespace

std::string job_parameters(Job& job, const JobOptions& opt) {
  io::ParameterFile file;
  job.declare(file);
  parse(file, opt);
  return file.print();
}

int run_job(Job& job, const JobOptions& opt) {
  io::ParameterFile file;
  job.declare(file);
  fs::path dir;
  try {
    dir = settle_input(job, file, opt);
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "ratchet: parameter error: %s\n", e.what());
    return exit_code(Status::parameter_error);
  }
  if (opt.validate_only) return 0;

  // From here on the input is valid: open the folder and record the parameters. A forced
  // rerun first removes what an earlier run wrote, so no stale file is mistaken for new.
  OutputFolder out(dir);
  if (!opt.resume) {
    if (opt.force) out.remove_recorded();
    out.write("parameters.prm", file.print());
  }
  try {
    return exit_code(job.run(out, opt));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: run failed: %s\n", e.what());
    io::Json summary;
    summary["status"] = status_name(Status::failed);
    summary["error"] = e.what();
    job.write_failure(out, summary);
    out.write("summary.json", summary.dump(2) + "\n");
    return exit_code(Status::failed);
  }
}

} // namespace ratchet
