// SPDX-License-Identifier: MIT
#include "coupling/jobs/job.h"

#include "coupling/io/json.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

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
  case Status::grains_lost:
    return "grains lost";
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
  case Status::grains_lost:
    return 4;
  }
  return 1;
}

namespace {

void parse(io::ParameterFile& file, const JobOptions& opt) {
  if (!opt.case_file.empty()) file.parse_file(opt.case_file);
  for (const auto& o : opt.overrides) file.apply_override(o);
}

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

/// The parameters that define a run: all but those a resume may change and the folder.
std::string definition_of(const io::ParameterFile& file, const std::vector<std::string>& free) {
  std::string d;
  for (const auto& [path, value] : file.values())
    if (!contains(free, path) && path != "output/directory") d += path + " = " + value + "\n";
  return d;
}

/// --resume: the run's own parameters.prm, then --set of what a resume may change only.
void parse_for_resume(Job& job, io::ParameterFile& file, const JobOptions& opt,
                      const fs::path& dir) {
  if (!opt.case_file.empty())
    throw ParameterError("--resume continues the run in " + dir.string() +
                         " with its own parameters.prm; give no case file (changes with --set: " +
                         "only run/cycles, run/progress interval, integration/threads)");
  if (!fs::is_regular_file(dir / "checkpoint.bin"))
    throw ParameterError("--resume: " + (dir / "checkpoint.bin").string() +
                         " does not exist (the run wrote no checkpoint yet: start it again "
                         "with --force)");
  file.parse_file((dir / "parameters.prm").string());
  const auto before = file.values();
  for (const auto& o : opt.overrides) file.apply_override(o);
  const auto after = file.values();
  const auto free = job.resume_changeable();
  for (std::size_t k = 0; k < after.size(); ++k)
    if (after[k].second != before[k].second && !contains(free, after[k].first)) {
      std::string allowed;
      for (const auto& f : free) allowed += (allowed.empty() ? "" : ", ") + f;
      throw ParameterError("--set " + after[k].first + " = " + after[k].second +
                           ": this parameter defines the run and cannot change on --resume "
                           "(it was " +
                           before[k].second + "; a resume may change " + allowed + ")");
    }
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
    parse_for_resume(job, file, opt, dir);
  } else {
    parse(file, opt);
    if (!opt.case_file.empty()) case_dir = fs::path(opt.case_file).parent_path().string();
  }
  job.set_definition(definition_of(file, job.resume_changeable()));
  const std::string description = job.prepare(case_dir, opt.resume);
  if (opt.resume)
    job.check_resume(dir);
  else
    dir = opt.output_dir.empty() ? fs::path(job.default_output_directory())
                                 : fs::path(opt.output_dir);
  if (opt.validate_only) {
    if (opt.output_rank)
      std::printf("%s: valid (%s)\n",
                  opt.resume              ? ("the run in " + dir.string()).c_str()
                  : opt.case_file.empty() ? "default case"
                                          : opt.case_file.c_str(),
                  description.c_str());
    return {};
  }
  if (!opt.resume && opt.output_rank && fs::exists(dir) && !fs::is_empty(dir) && !opt.force)
    throw ParameterError("output directory " + dir.string() +
                         " exists and is not empty (use --force to overwrite" +
                         (job.resumable() ? ", --resume to continue)" : ")"));
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw ParameterError("output directory " + dir.string() + " is a file");
  job.check_output_directory(dir);
  return dir;
}

/// Write what the job keeps of a failed run, then the summary; a second failure (a full disk
/// fails the large files first) is reported, not thrown.
void write_failure_summary(Job& job, OutputFolder& out, const std::string& error) {
  io::Json summary;
  summary["status"] = status_name(Status::failed);
  summary["error"] = printable_line(error); // JSON needs valid UTF-8
  try {
    job.write_failure(out, summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: the failed state could not be written: %s\n",
                 printable_line(e.what()).c_str());
  }
  try {
    out.write("summary.json", summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: the failure summary could not be written: %s\n",
                 printable_line(e.what()).c_str());
  }
}

} // namespace

std::map<std::string, std::string> definition_values(const std::string& definition) {
  std::map<std::string, std::string> m;
  std::istringstream in(definition);
  for (std::string line; std::getline(in, line);)
    if (const auto eq = line.find(" = "); eq != std::string::npos)
      m[line.substr(0, eq)] = line.substr(eq + 3);
  return m;
}

std::string checked_definition(Job& job, const JobOptions& opt) {
  io::ParameterFile file;
  job.declare(file);
  parse(file, opt);
  job.set_definition(definition_of(file, job.resume_changeable()));
  job.prepare(opt.case_file.empty() ? "" : fs::path(opt.case_file).parent_path().string(), false);
  return job.definition();
}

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
  int code = 0;
  try {
    dir = settle_input(job, file, opt);
  } catch (const ParameterError& e) {
    // Only one rank of a job spread over MPI ranks reports (they all see the same input).
    if (opt.output_rank)
      std::fprintf(stderr, "ratchet: parameter error: %s\n", printable_line(e.what()).c_str());
    code = exit_code(Status::parameter_error);
  } catch (const std::exception& e) { // the file system refused to answer (permissions)
    std::fprintf(stderr, "ratchet: error: %s\n", printable_line(e.what()).c_str());
    code = exit_code(Status::failed);
  }

  // From here on the input is valid: open the folder and record the parameters (a resume
  // records the ones it changed). A forced rerun first removes what an earlier run wrote, so
  // no stale file is mistaken for new.
  std::unique_ptr<OutputFolder> out;
  if (code == 0 && !opt.validate_only && opt.output_rank) try {
      out = std::make_unique<OutputFolder>(dir);
      if (opt.force && !opt.resume) out->remove_recorded();
      out->write("parameters.prm", file.print());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ratchet: cannot prepare the output folder: %s\n",
                   printable_line(e.what()).c_str());
      code = exit_code(Status::failed);
    }
  code = job.agree(code);
  if (code != 0 || opt.validate_only) return code;
  if (!opt.output_rank) {
    try {
      return exit_code(job.compute(opt));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ratchet: run failed: %s\n", printable_line(e.what()).c_str());
      return exit_code(Status::failed);
    }
  }
  try {
    return exit_code(job.run(*out, opt));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: run failed: %s\n", printable_line(e.what()).c_str());
    write_failure_summary(job, *out, e.what());
    return exit_code(Status::failed);
  }
}

} // namespace ratchet
