// SPDX-License-Identifier: MIT
// The ratchet executable: parses the command line and hands over to a job.
#include "coupling/calibration/ranks.h"
#include "coupling/jobs/calibrate_job.h"
#include "coupling/jobs/continuum_job.h"
#include "coupling/jobs/dem_job.h"
#include "coupling/jobs/predict_job.h"
#include "coupling/jobs/sweep_job.h"
#include "coupling/jobs/verify_job.h"
#include "coupling/version.h"

#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

const char* kUsage =
    "Usage: ratchet <command> [options]\n"
    "\n"
    "Commands:\n"
    "  dem [CASE.prm]         run a DEM simulation (without CASE.prm: the embedded default case,\n"
    "                         2 sections, 682 grains, 3 cycles at 105 rpm)\n"
    "  continuum [CASE.prm]   run the two-layer continuum model to steady state, at\n"
    "                         shaking/frequency or over the sweep/frequencies list (without\n"
    "                         CASE.prm: the default experiment of 'dem', illustrative closures)\n"
    "  calibrate [CASE.prm]   measure the continuum closures of the case's scene by short DEM\n"
    "                         runs of its periodic cell at each calibration/frequencies value\n"
    "                         (imposed body forces, cached, extended to the target error);\n"
    "                         writes closures.csv for the continuum model\n"
    "  predict [CASE.prm] --closures TABLE\n"
    "                         the calibrated continuum model's sigma_s(N), P', kappa and the\n"
    "                         optimal frequency, with the uncertainty from the closure errors\n"
    "                         (calibration.csv beside TABLE); CASE.prm is a continuum case\n"
    "  verify [CASE.prm] --closures TABLE\n"
    "                         predict, then full DEM of the calibrated scene (parameters.prm\n"
    "                         beside TABLE) at the same frequencies, verification/seeds runs\n"
    "                         each (cached), compared at prediction/observation cycles\n"
    "  sweep [CASE.prm] --closures TABLE\n"
    "                         the calibrated model over designs: N x taper angle x offset x\n"
    "                         sections x fill x size ratio (design sweep/...); the best design\n"
    "                         and the paper's findings; points no calibration covers are\n"
    "                         listed, never extrapolated (tables of one scene at several taper\n"
    "                         angles: design sweep/closure tables)\n"
    "  parameters [dem|continuum|calibrate|predict|verify|sweep] [CASE.prm]\n"
    "                         print the documented parameter file of a command ('dem' by\n"
    "                         default): defaults, or the case with its --set overrides\n"
    "\n"
    "Options of the run commands:\n"
    "  --set SECTION/NAME=VALUE  override one parameter (repeatable), e.g.\n"
    "                            --set \"shaking/frequency=110\"\n"
    "  --output-dir DIR          output folder (default: output/directory of the case)\n"
    "  --threads N               OpenMP threads (same as --set integration/threads=N)\n"
    "  --closures TABLE          predict, verify, sweep: the closure table (same as --set "
    "closures/source=table\n"
    "                            --set \"closures/table file=TABLE\")\n"
    "  --resume                  continue the run in --output-dir from its last checkpoint\n"
    "                            (dem only; --set may change only run/cycles, run/progress\n"
    "                            interval and integration/threads)\n"
    "  --force                   write into an existing, non-empty output folder\n"
    "  --quiet                   no progress lines\n"
    "  --validate                check the case and exit (0 valid, 2 not)\n"
    "\n"
    "  --help, -h                this text\n"
    "  --version                 the version\n"
    "\n"
    "Exit codes: 0 success, 1 runtime, numerical or write failure, 2 usage or parameter error\n"
    "(nothing written), 3 run finished with a broken invariant, 4 grains left the channel (the\n"
    "run stopped there; see its summary.json; status vocabulary in docs/summary-json.md).\n";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "ratchet: %s (see ratchet --help)\n", ratchet::printable_line(msg).c_str());
  return 2;
}

} // namespace

int main(int argc, char** argv) {
  // Progress lines reach a log file as they happen, not in 4 kB blocks.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, which the run reports and
  // survives with its last checkpoint, instead of killing the process.
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) return usage_error("no command given");
  const std::string command = argv[1];
  if (command == "--help" || command == "-h" || command == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "--version") {
    std::printf("ratchet %s\n", ratchet::kVersion);
    return 0;
  }
  try {
    if (command != "dem" && command != "continuum" && command != "calibrate" &&
        command != "predict" && command != "verify" && command != "sweep" &&
        command != "parameters")
      return usage_error("unknown command '" + command + "'");
    ratchet::JobOptions o;
    int first = 2;
    std::string model = "dem";
    if (command == "parameters" && argc > 2 &&
        (std::strcmp(argv[2], "dem") == 0 || std::strcmp(argv[2], "continuum") == 0 ||
         std::strcmp(argv[2], "calibrate") == 0 || std::strcmp(argv[2], "predict") == 0 ||
         std::strcmp(argv[2], "verify") == 0 || std::strcmp(argv[2], "sweep") == 0))
      model = argv[2], first = 3;
    for (int k = first; k < argc; ++k) {
      const std::string a = argv[k];
      auto value = [&](const char* what) -> std::string {
        if (k + 1 >= argc) throw std::invalid_argument(a + " needs " + what);
        return argv[++k];
      };
      if (a == "--set")
        o.overrides.push_back(value("SECTION/NAME=VALUE"));
      else if (a == "--output-dir")
        o.output_dir = value("a folder");
      else if (a == "--threads")
        o.overrides.push_back("integration/threads=" + value("a number"));
      else if (a == "--closures") {
        o.overrides.push_back("closures/source=table");
        o.overrides.push_back("closures/table file=" + value("a closure table (CSV)"));
      } else if (a == "--resume")
        o.resume = true;
      else if (a == "--force")
        o.force = true;
      else if (a == "--quiet")
        o.quiet = true;
      else if (a == "--validate")
        o.validate_only = true;
      else if (a == "--help" || a == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (!a.empty() && a[0] == '-')
        throw std::invalid_argument("unknown option '" + a + "'");
      else if (o.case_file.empty())
        o.case_file = a;
      else
        throw std::invalid_argument("more than one case file ('" + o.case_file + "', '" + a + "')");
    }
    if (command != "parameters") model = command;
    std::unique_ptr<ratchet::Job> job;
    if (model == "dem")
      job = std::make_unique<ratchet::DemJob>();
    else if (model == "calibrate")
      job = std::make_unique<ratchet::CalibrateJob>();
    else if (model == "predict")
      job = std::make_unique<ratchet::PredictJob>();
    else if (model == "verify")
      job = std::make_unique<ratchet::VerifyJob>();
    else if (model == "sweep")
      job = std::make_unique<ratchet::SweepJob>();
    else
      job = std::make_unique<ratchet::ContinuumJob>();
    if (command == "parameters") {
      std::fputs(ratchet::job_parameters(*job, o).c_str(), stdout);
      return 0;
    }
    if (o.resume && !job->resumable()) return usage_error("--resume is for 'dem' runs only");
    if (model != "calibrate" && model != "verify" && model != "sweep")
      return ratchet::run_job(*job, o);
    // Under mpirun the calibration's and the verification's DEM runs and the sweep's designs
    // spread over the ranks; rank 0 writes the results.
    ratchet::ranks::Session mpi(argc, argv);
    o.output_rank = ratchet::ranks::rank() == 0;
    return ratchet::run_job(*job, o);
  } catch (const ratchet::ParameterError& e) {
    std::fprintf(stderr, "ratchet: parameter error: %s\n",
                 ratchet::printable_line(e.what()).c_str());
    return 2;
  } catch (const std::invalid_argument& e) {
    return usage_error(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: error: %s\n", ratchet::printable_line(e.what()).c_str());
    return 1;
  }
}
