// SPDX-License-Identifier: MIT
// Fuzzed inputs: seeded random byte flips, insertions, deletions and truncations of a valid
// checkpoint, case file, CSV state, sidewall polyline and closure table. Hundreds of variants
// are validated in-process (run_job with validate_only, each in a forked child so that a crash
// or a hang is seen and does not end the test binary), a smaller sample through the
// executable. Every variant ends with exit 0 (the bytes still mean a valid input) or 2 (one
// printable "ratchet: " line), never a signal, and writes nothing; a changed checkpoint is
// always exit 2 naming checkpoint.bin (it carries a checksum). RATCHET_FUZZ_SEED=N replays.
#include "coupling/base/parameter_error.h"
#include "coupling/jobs/continuum_job.h"
#include "coupling/jobs/dem_job.h"
#include "tests/reliability/reliability_support.h"

#include <random>

namespace ratchet::reliability {
namespace {

using Rng = std::mt19937_64;

/// One random change of `bytes`, described in `what`.
std::string mutate(const std::string& bytes, Rng& rng, std::string& what) {
  static const std::vector<std::string> tokens = {"nan",
                                                  "inf",
                                                  "-inf",
                                                  "-1",
                                                  "0",
                                                  "1e308",
                                                  "1e-320",
                                                  "\n",
                                                  "\r\n",
                                                  "=",
                                                  ",",
                                                  " ",
                                                  "#",
                                                  "end\n",
                                                  "subsection x\n",
                                                  "set",
                                                  "/",
                                                  "\"",
                                                  "\\",
                                                  "\xff\xfe",
                                                  std::string(1, '\0'),
                                                  "99999999999999999999",
                                                  "0x10",
                                                  "left 0 0\n",
                                                  "right 1e9 5\n",
                                                  "\x1b[2J"};
  std::string b = bytes;
  const int kind = static_cast<int>(rng() % 5);
  char text[160];
  if (kind == 0 || b.empty()) { // flip 1 to 4 bytes
    const int n = 1 + static_cast<int>(rng() % 4);
    what = "flip";
    for (int k = 0; k < n && !b.empty(); ++k) {
      const std::size_t at = pick(rng, b.size());
      const int mask = 1 + static_cast<int>(rng() % 255);
      b[at] = static_cast<char>(b[at] ^ mask);
      std::snprintf(text, sizeof text, " @%zu^0x%02x", at, mask);
      what += text;
    }
  } else if (kind == 1) { // insert random bytes
    const std::size_t at = pick(rng, b.size() + 1), n = 1 + pick(rng, 16);
    std::string ins(n, '\0');
    for (auto& c : ins) c = static_cast<char>(rng());
    b.insert(at, ins);
    std::snprintf(text, sizeof text, "insert %zu random bytes @%zu", n, at);
    what = text;
  } else if (kind == 2) { // insert a token that means something to a parser
    const std::size_t at = pick(rng, b.size() + 1);
    const std::string& t = tokens[pick(rng, tokens.size())];
    b.insert(at, t);
    std::snprintf(text, sizeof text, "insert token #%zu (%zu bytes) @%zu",
                  static_cast<std::size_t>(&t - tokens.data()), t.size(), at);
    what = text;
  } else if (kind == 3) { // delete a range
    const std::size_t at = pick(rng, b.size()),
                      n = 1 + pick(rng, std::min<std::size_t>(64, b.size() - at));
    b.erase(at, n);
    std::snprintf(text, sizeof text, "delete %zu bytes @%zu", n, at);
    what = text;
  } else { // truncate
    const std::size_t n = pick(rng, b.size());
    b.resize(n);
    std::snprintf(text, sizeof text, "truncate to %zu bytes", n);
    what = text;
  }
  if (b == bytes) { // a flip cannot undo itself, but an insert-then-nothing could: force a change
    b += '\x01';
    what += " + byte 0x01 appended";
  }
  return b;
}

/// What the ratchet executable's main does around run_job: exceptions become exit codes.
int as_main_would(const std::function<int()>& job) {
  try {
    return job();
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "ratchet: parameter error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "ratchet: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet: error: %s\n", e.what());
    return 1;
  }
}

/// One kind of input to fuzz: its valid bytes, where a variant goes, and how it is checked.
struct Target {
  std::string name;
  fs::path valid;                   ///< the valid input
  bool checkpoint = false;          ///< a checkpoint: every change must give exit 2
  std::string model = "dem";        ///< dem | continuum
  std::vector<std::string> options; ///< --set overrides; "{file}" is the variant's path
};

Target target(const std::string& name) {
  if (name == "checkpoint") return {name, "", true, "dem", {}};
  if (name == "case_file") return {name, kValid / "tiny_dem.prm", false, "dem", {}};
  if (name == "csv_state")
    return {name,
            kValid / "state.csv",
            false,
            "dem",
            {"initial state/source=csv", "initial state/file={file}"}};
  if (name == "polyline")
    return {name,
            kValid / "walls.txt",
            false,
            "dem",
            {"channel/layout=polyline file", "channel/sidewall file={file}"}};
  return {name,
          kValid / "closures.csv",
          false,
          "continuum",
          {"closures/source=table", "closures/table file={file}"}};
}

struct Tally {
  std::map<std::string, int> outcomes; ///< "exit 0", "exit 2", "signal 11 ..." -> count
  std::vector<std::string> failures;
  int variants = 0;
};

/// Check one variant's outcome; a failure is recorded with what made it.
void judge(const Target& t, const ProcessResult& r, const std::string& changes,
           const std::string& label, Tally& tally) {
  ++tally.variants;
  ++tally.outcomes[r.status_text().substr(0, r.timed_out ? 9 : std::string::npos)];
  std::string problem;
  if (!r.exited())
    problem = r.status_text();
  else if (t.checkpoint && r.exit_code != 2)
    problem = "exit " + std::to_string(r.exit_code) + " for a changed checkpoint (expected 2)";
  else if (r.exit_code != 0 && r.exit_code != 2)
    problem = "exit " + std::to_string(r.exit_code) + " (expected 0 or 2)";
  else if (!unprintable(r.err).empty())
    problem = "unprintable stderr: " + unprintable(r.err);
  else if (!unprintable(r.out).empty())
    problem = "unprintable stdout: " + unprintable(r.out);
  else if (r.exit_code == 2 && !message_shape(r.err).empty())
    problem = message_shape(r.err);
  else if (t.checkpoint && r.err.find("checkpoint.bin") == std::string::npos)
    problem = "the message does not name checkpoint.bin";
  else if (!changes.empty())
    problem = "files written or changed:\n" + changes;
  if (problem.empty()) return;
  const std::string first =
      lines_of(r.err).empty() ? "" : escaped(lines_of(r.err)[0].substr(0, 300));
  tally.failures.push_back(label + ": " + problem + "\n      stderr: " + first);
}

void report(const Target& t, const std::string& where, const Tally& tally, std::uint64_t seed) {
  std::string hist;
  for (const auto& [k, n] : tally.outcomes) hist += "  " + k + ": " + std::to_string(n);
  std::printf("[ fuzz     ] %s %s: %d variants,%s\n", t.name.c_str(), where.c_str(), tally.variants,
              hist.c_str());
  std::string list;
  for (std::size_t k = 0; k < tally.failures.size() && k < 25; ++k)
    list += "  " + tally.failures[k] + "\n";
  EXPECT_TRUE(tally.failures.empty())
      << tally.failures.size() << " of " << tally.variants << " " << t.name << " variants ("
      << where << ", seed " << seed << ") failed; the first:\n"
      << list;
}

class Fuzz : public ::testing::TestWithParam<std::string> {};

TEST_P(Fuzz, NeverCrashesNeverWritesOnBadInput) {
  const Target t = target(GetParam());
  const std::uint64_t seed = test_seed("RATCHET_FUZZ_SEED", 20261216);
  Rng rng(seed ^ fnv1a(t.name));
  const int in_process = std::getenv("RATCHET_FUZZ_VARIANTS")
                             ? std::atoi(std::getenv("RATCHET_FUZZ_VARIANTS"))
                             : 100,
            through_exe = 5;

  TempDir tmp("fuzz-" + t.name);
  const fs::path cwd = tmp / "cwd", out = tmp / "out", input = tmp / "input";
  fs::create_directories(cwd);
  fs::path run;
  std::string valid;
  if (t.checkpoint) {
    run = tmp / "run";
    ASSERT_NO_THROW(copy_tree(tiny_run_folder(), run));
    valid = read_file(run / "checkpoint.bin");
  } else {
    valid = read_file(t.valid);
  }
  const fs::path file = t.checkpoint ? run / "checkpoint.bin"
                                     : fs::path(input.string() + t.valid.extension().string());

  auto options_for = [&](const fs::path& variant) {
    JobOptions o;
    o.validate_only = true;
    o.quiet = true;
    if (t.checkpoint) {
      o.resume = true;
      o.output_dir = run.string();
    } else {
      o.output_dir = out.string();
      if (t.name == "case_file")
        o.case_file = variant.string();
      else
        o.case_file = (kValid / "tiny_dem.prm").string();
      if (t.model == "continuum") o.case_file.clear();
      for (auto s : t.options) {
        const auto p = s.find("{file}");
        if (p != std::string::npos) s.replace(p, 6, variant.string());
        o.overrides.push_back(s);
      }
    }
    return o;
  };

  // The job's --validate in a forked child, as the executable's main would run it.
  auto validate_in_child = [&](const JobOptions& o) {
    return run_in_child(
        [&] {
          return as_main_would([&] {
            if (t.model == "dem") {
              DemJob job;
              return run_job(job, o);
            }
            ContinuumJob job;
            return run_job(job, o);
          });
        },
        {30, cwd});
  };

  // The valid input itself passes.
  {
    if (!t.checkpoint) write_file(file, valid);
    const JobOptions o = options_for(file);
    const ProcessResult r = validate_in_child(o);
    ASSERT_TRUE(r.exited() && r.exit_code == 0) << "the valid input fails:\n" << r.describe();
  }

  // In-process variants.
  Tally inproc;
  for (int k = 0; k < in_process; ++k) {
    std::string what;
    const std::string bytes = mutate(valid, rng, what);
    write_file(file, bytes);
    const TreeHash before = hash_tree(tmp.path());
    const JobOptions o = options_for(file);
    const ProcessResult r = validate_in_child(o);
    judge(t, r, tree_changes(before, hash_tree(tmp.path())),
          "variant " + std::to_string(k) + " (" + what + ")", inproc);
  }
  report(t, "in-process --validate", inproc, seed);

  // Through the executable: a checkpoint variant is resumed for real, the other inputs are
  // validated (a mutated case may well describe a long run).
  Tally exe;
  for (int k = 0; k < through_exe; ++k) {
    std::string what;
    const std::string bytes = mutate(valid, rng, what);
    write_file(file, bytes);
    std::vector<std::string> args{t.model};
    const JobOptions o = options_for(file);
    if (!o.case_file.empty()) args.push_back(o.case_file);
    if (t.checkpoint)
      args.insert(args.end(), {"--resume", "--output-dir", run.string()});
    else
      args.insert(args.end(), {"--validate", "--output-dir", out.string()});
    for (const auto& s : o.overrides) args.insert(args.end(), {"--set", s});
    args.push_back("--quiet");
    const TreeHash before = hash_tree(tmp.path());
    const ProcessResult r = run_ratchet(args, {60, cwd});
    judge(t, r,
          r.exit_code == 2 || !t.checkpoint ? tree_changes(before, hash_tree(tmp.path())) : "",
          "executable variant " + std::to_string(k) + " (" + what + ")", exe);
    if (t.checkpoint && r.exit_code != 2) { // it was accepted and ran: start from the copy again
      fs::remove_all(run);
      copy_tree(tiny_run_folder(), run);
    }
  }
  report(t, "executable", exe, seed);
}

INSTANTIATE_TEST_SUITE_P(Inputs, Fuzz,
                         ::testing::Values("checkpoint", "case_file", "csv_state", "polyline",
                                           "closure_table"),
                         [](const auto& info) { return info.param; });

} // namespace
} // namespace ratchet::reliability
