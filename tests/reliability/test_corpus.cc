// SPDX-License-Identifier: MIT
// The corpus of bad inputs and faults (corpus/cases.txt, one test per line): each command line
// gives its documented exit code, never a signal, one printable error line starting
// "ratchet: " that names what is wrong, and on exit 2 (or --validate) writes nothing at all.
#include "tests/reliability/reliability_support.h"

#include <random>

namespace ratchet::reliability {
namespace {

struct CorpusCase {
  std::string name;
  int exit_code = 0;
  std::string prep;
  std::string message;
  std::vector<std::string> args; ///< with placeholders
  int line = 0;
};

/// Split a manifest line into fields: whitespace-separated, "quoted" with escapes.
std::vector<std::string> fields_of(const std::string& line, int lineno, std::vector<bool>& quoted) {
  std::vector<std::string> f;
  quoted.clear();
  std::size_t i = 0;
  auto bad = [&](const std::string& what) {
    throw std::runtime_error("cases.txt line " + std::to_string(lineno) + ": " + what);
  };
  while (true) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size()) break;
    std::string t;
    if (line[i] != '"') {
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) t += line[i++];
      f.push_back(t);
      quoted.push_back(false);
      continue;
    }
    for (++i;; ++i) {
      if (i >= line.size()) bad("unterminated quote");
      const char c = line[i];
      if (c == '"') break;
      if (c != '\\') {
        t += c;
        continue;
      }
      if (++i >= line.size()) bad("dangling backslash");
      switch (line[i]) {
      case 'n':
        t += '\n';
        break;
      case 'r':
        t += '\r';
        break;
      case 't':
        t += '\t';
        break;
      case 'x':
        if (i + 2 >= line.size()) bad("short \\x escape");
        t += static_cast<char>(std::stoi(line.substr(i + 1, 2), nullptr, 16));
        i += 2;
        break;
      default:
        t += line[i];
      }
    }
    ++i;
    f.push_back(t);
    quoted.push_back(true);
  }
  return f;
}

std::vector<CorpusCase> load_corpus() {
  std::vector<CorpusCase> cases;
  std::map<std::string, std::vector<std::pair<std::string, bool>>> macros;
  std::istringstream in(read_file(kCorpus / "cases.txt"));
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::vector<bool> quoted;
    const auto f = fields_of(line, lineno, quoted);
    if (f.empty() || (!quoted[0] && f[0][0] == '#')) continue;
    // Expand $macros (unquoted fields only), keeping whether each field was quoted.
    std::vector<std::pair<std::string, bool>> g;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (!quoted[k] && f[k][0] == '$') {
        const auto it = macros.find(f[k].substr(1));
        if (it == macros.end())
          throw std::runtime_error("cases.txt line " + std::to_string(lineno) + ": unknown macro " +
                                   f[k]);
        g.insert(g.end(), it->second.begin(), it->second.end());
      } else {
        g.emplace_back(f[k], quoted[k]);
      }
    }
    if (g[0].first == "define") {
      macros[g.at(1).first] = {g.begin() + 2, g.end()};
      continue;
    }
    if (g.size() < 4)
      throw std::runtime_error("cases.txt line " + std::to_string(lineno) +
                               ": needs name, exit, prep and message");
    CorpusCase c;
    c.name = g[0].first;
    c.exit_code = std::stoi(g[1].first);
    c.prep = g[2].first;
    c.message = g[3].first;
    for (std::size_t k = 4; k < g.size(); ++k) c.args.push_back(g[k].first);
    c.line = lineno;
    for (char ch : c.name)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_')
        throw std::runtime_error("cases.txt line " + std::to_string(lineno) + ": bad name");
    cases.push_back(std::move(c));
  }
  return cases;
}

const std::vector<CorpusCase>& corpus() {
  static const std::vector<CorpusCase> cases = load_corpus();
  return cases;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size())
    s.replace(p, from.size(), to);
  return s;
}

/// A position in a file of `size` bytes: "n", "-n" (from the end) or "n%".
std::size_t position(const std::string& spec, std::size_t size) {
  if (!spec.empty() && spec.back() == '%')
    return size * std::stoul(spec.substr(0, spec.size() - 1)) / 100;
  const long v = std::stol(spec);
  return v < 0 ? size - static_cast<std::size_t>(-v) : static_cast<std::size_t>(v);
}

/// Set S/N = V in a parameter file as Ratchet prints it (subsection blocks, "set N = V").
std::string with_parameter(const std::string& prm, const std::string& assignment) {
  const auto slash = assignment.rfind('/', assignment.find('='));
  const auto eq = assignment.find('=');
  const std::string section = assignment.substr(0, slash);
  const std::string name = assignment.substr(slash + 1, eq - slash - 1);
  const std::string value = assignment.substr(eq + 1);
  std::vector<std::string> path;
  std::string out, line;
  std::istringstream in(prm);
  bool done = false;
  while (std::getline(in, line)) {
    std::string t = line.substr(std::min(line.size(), line.find_first_not_of(" \t")));
    if (t.rfind("subsection ", 0) == 0) path.push_back(t.substr(11));
    if (t == "end" && !path.empty()) path.pop_back();
    std::string joined;
    for (const auto& p : path) joined += (joined.empty() ? "" : "/") + p;
    if (joined == section && t.rfind("set ", 0) == 0) {
      std::string n = t.substr(4, t.find('=') - 4);
      n.erase(n.find_last_not_of(" \t") + 1);
      if (n == name) line = "  set " + name + " = " + value, done = true;
    }
    out += line + "\n";
  }
  if (!done) throw std::runtime_error("parameters.prm has no " + section + "/" + name);
  return out;
}

// gtest names a failing case by its name, not by its bytes.
void PrintTo(const CorpusCase& c, std::ostream* os) {
  *os << c.name;
}

class CorpusCaseTest : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(CorpusCaseTest, Run) {
  const CorpusCase& c = GetParam();
  TempDir tmp(c.name);
  const fs::path cwd = tmp / "cwd", dir = tmp / "dir", out = tmp / "out", run = tmp / "run",
                 file = tmp / "file.txt";
  fs::create_directories(cwd);
  fs::create_directories(dir);
  write_file(file, "a user's own file\n");

  // Preparation.
  std::mt19937_64 rng(fnv1a(c.name));
  if (c.prep.rfind("run", 0) == 0) {
    ASSERT_NO_THROW(copy_tree(tiny_run_folder(), run));
    const fs::path ckpt = run / "checkpoint.bin";
    const std::string op = c.prep.size() > 4 ? c.prep.substr(4) : "";
    const std::string key = op.substr(0, op.find('='));
    const std::string arg = op.find('=') == std::string::npos ? "" : op.substr(op.find('=') + 1);
    std::string bytes = read_file(ckpt);
    if (key.empty()) {
    } else if (key == "truncate") {
      const std::size_t n = position(arg, bytes.size());
      ASSERT_LT(n, bytes.size());
      write_file(ckpt, bytes.substr(0, n));
    } else if (key == "flip") {
      const std::size_t at = position(arg, bytes.size());
      ASSERT_LT(at, bytes.size());
      bytes[at] = static_cast<char>(~bytes[at]);
      write_file(ckpt, bytes);
    } else if (key == "empty") {
      write_file(ckpt, "");
    } else if (key == "magic") {
      ASSERT_GE(bytes.size(), 8u);
      write_file(ckpt, "NOTRATCH" + bytes.substr(8));
    } else if (key == "append") {
      std::string junk(64, '\0');
      for (auto& ch : junk) ch = static_cast<char>(rng());
      write_file(ckpt, bytes + junk);
    } else if (key == "dir") {
      fs::remove(ckpt);
      fs::create_directories(ckpt / "inside");
    } else if (key == "foreign") {
      write_file(ckpt, read_file(run / "time_series.h5"));
    } else if (key == "remove") {
      ASSERT_TRUE(fs::remove(run / arg)) << arg;
    } else if (key == "garbage") {
      std::string junk(1024, '\0');
      for (auto& ch : junk) ch = static_cast<char>(rng());
      write_file(run / arg, junk);
    } else if (key == "prm") {
      ASSERT_NO_THROW(write_file(run / "parameters.prm",
                                 with_parameter(read_file(run / "parameters.prm"), arg)));
    } else {
      FAIL() << "unknown prep " << c.prep;
    }
  } else if (c.prep == "huge") {
    std::ofstream f(dir / "huge.prm", std::ios::binary);
    f << read_file(kValid / "tiny_dem.prm");
    const std::string chunk(1 << 20, 'x');
    for (int k = 0; k < 16; ++k) f << chunk;
    f << " = 1\n";
  } else if (c.prep == "self_include") {
    write_file(dir / "self.prm", "subsection grains\n  set small count = 80\nend\ninclude " +
                                     (dir / "self.prm").string() + "\n");
  } else if (c.prep != "-") {
    FAIL() << "unknown prep " << c.prep;
  }

  auto expand = [&](std::string s) {
    const std::pair<const char*, std::string> subs[] = {
        {"{tiny}", (kValid / "tiny_dem.prm").string()},
        {"{valid}", kValid.string()},
        {"{corpus}", kCorpus.string()},
        {"{case}", (kCorpus / "case").string()},
        {"{csv}", (kCorpus / "csv").string()},
        {"{polyline}", (kCorpus / "polyline").string()},
        {"{closures}", (kCorpus / "closures").string()},
        {"{out}", out.string()},
        {"{run}", run.string()},
        {"{tmp}", dir.string()},
        {"{file}", file.string()}};
    for (const auto& [from, to] : subs) s = replace_all(s, from, to);
    return s;
  };
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(expand(a));
  const std::string message = expand(c.message);
  const bool validate = std::find(args.begin(), args.end(), "--validate") != args.end();

  std::string command = "ratchet";
  for (const auto& a : args) command += " " + shell_quote(a);
  SCOPED_TRACE("cases.txt line " + std::to_string(c.line) + ": " + command.substr(0, 400));

  const TreeHash before = hash_tree(tmp.path());
  const ProcessResult r = run_ratchet(args, {10, cwd});
  const TreeHash after = hash_tree(tmp.path());

  ASSERT_TRUE(r.exited()) << r.describe();
  EXPECT_EQ(r.exit_code, c.exit_code) << r.describe();
  EXPECT_EQ(unprintable(r.err), "") << "stderr: " << escaped(r.err.substr(0, 2000));
  EXPECT_EQ(unprintable(r.out), "") << "stdout: " << escaped(r.out.substr(0, 2000));
  for (const auto& l : lines_of(r.err))
    EXPECT_LE(l.size(), 2000u) << "a stderr line of " << l.size() << " bytes";
  // The message: checked where the run did end with exit 2 (a wrong exit code is reported
  // above, with the output).
  if (r.exit_code == 2) {
    EXPECT_EQ(message_shape(r.err), "") << "stderr:\n" << escaped(r.err.substr(0, 2000));
    const std::string first = lines_of(r.err).empty() ? "" : lines_of(r.err)[0];
    if (c.exit_code == 2) {
      EXPECT_NE(first.find(message), std::string::npos)
          << "'" << message << "' missing in the error line: " << escaped(first.substr(0, 2000));
    }
  } else if (r.exit_code == 0 && c.exit_code == 0 && !message.empty()) {
    EXPECT_NE((r.out + r.err).find(message), std::string::npos)
        << "'" << message << "' missing in the output:\n"
        << r.describe();
  }
  if (c.exit_code == 2 || r.exit_code == 2 || validate) {
    EXPECT_EQ(tree_changes(before, after), "") << "files written or changed:";
  }
}

std::string case_name(const ::testing::TestParamInfo<CorpusCase>& info) {
  return info.param.name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, CorpusCaseTest, ::testing::ValuesIn(corpus()), case_name);

// The manifest itself: enough cases, unique names, every corpus file used by some case.
TEST(CorpusManifest, CoversTheCorpus) {
  const auto& cases = corpus();
  EXPECT_GE(cases.size(), 100u);
  std::set<std::string> names;
  std::string all_args;
  for (const auto& c : cases) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate name " << c.name;
    for (const auto& a : c.args) all_args += a + "\n";
  }
  for (const char* sub : {"case", "csv", "polyline", "closures"})
    for (const auto& e : fs::directory_iterator(kCorpus / sub)) {
      const std::string ref = std::string("{") + sub + "}/" + e.path().filename().string();
      EXPECT_NE(all_args.find(ref), std::string::npos) << ref << " is used by no case";
    }
}

} // namespace
} // namespace ratchet::reliability
