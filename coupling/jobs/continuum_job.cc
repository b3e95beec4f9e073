// SPDX-License-Identifier: MIT
#include "coupling/jobs/continuum_job.h"

#include "coupling/base/wall_clock.h"
#include "coupling/jobs/continuum_report.h"
#include "coupling/version.h"

#include <cstdio>

namespace ratchet {

using continuum::big_layer;
using continuum::small_layer;

std::string ContinuumJob::prepare(const std::string& case_dir, bool /*resuming*/) {
  case_.prepare(case_dir);
  char text[160];
  std::snprintf(text, sizeof text, "%s, %d sections, %zu frequencies", case_.model.geometry.c_str(),
                case_.experiment.channel.sections, case_.frequencies().size());
  return text;
}

Status ContinuumJob::run(OutputFolder& out, const JobOptions& opt) {
  const double t_start = wall_now();
  const auto frequencies = case_.frequencies();
  const bool sweep = frequencies.size() > 1;
  std::printf("Ratchet %s continuum: %s, %d sections, %u cells, %zu frequenc%s\n", kVersion,
              case_.model.geometry.c_str(), case_.experiment.channel.sections, case_.cells(),
              frequencies.size(), sweep ? "ies" : "y");
  std::vector<ContinuumResult> results;
  for (double rpm : frequencies) {
    char sub[32];
    std::snprintf(sub, sizeof sub, "N%g", rpm);
    ContinuumReporter reporter(out, sweep ? sub : "", case_, opt.quiet);
    try {
      results.push_back(run_continuum(case_, rpm, reporter.observer(rpm)));
    } catch (...) {
      reporter.write_series();
      throw;
    }
    const ContinuumResult& r = results.back();
    reporter.write_results(r);
    std::printf("  N = %6.1f rpm: sigma_s = %.4f, P' = %.4e, kappa = %.4g, %s at t = %.4g, "
                "%ld steps, %.3f s\n",
                rpm, r.final.segregation_index, r.final.pressure_gradient, r.final.kappa,
                r.report.steady ? "steady" : "NOT steady", r.report.time, r.report.steps,
                r.seconds);
    for (continuum::Layer l : {big_layer, small_layer})
      if (r.frozen(l))
        std::printf("    note: the %s layer relaxes on t ~ %.2g, over 100 x the time reached: "
                    "effectively frozen at this N (sigma_s is that of the state reached)\n",
                    l == big_layer ? "big" : "small", r.relaxation[l]);
    for (const std::string& b : r.broken)
      std::fprintf(stderr, "ratchet: N = %g rpm: invariant broken: %s\n", rpm, b.c_str());
    std::fflush(stdout);
  }
  if (sweep) write_sweep(out, results, wall_now() - t_start);
  std::printf("done in %.3f s; output in %s\n", wall_now() - t_start, out.path().c_str());
  // A run that broke an invariant wrote its results (to look at) but must not pass as fine.
  for (const auto& r : results)
    if (!r.broken.empty()) {
      std::fprintf(stderr, "ratchet: invariants broken (see invariants in summary.json): the "
                           "results are not trustworthy; try a tighter time/relative tolerance\n");
      return Status::invariant_broken;
    }
  return Status::completed;
}

} // namespace ratchet
