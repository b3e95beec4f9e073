// SPDX-License-Identifier: MIT
#pragma once
// What the reliability tests share: run the `ratchet` executable (or a function in a forked
// child) with a timeout, capturing stdout, stderr, exit status and signal; per-test temporary
// folders; a folder's content hash (to prove nothing was written); the shape of an error
// message (one printable line starting "ratchet: "); a tiny real DEM run to derive checkpoint
// faults from.

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <map>
#include <poll.h>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#ifndef RATCHET_EXE
#error "RATCHET_EXE (the path of the ratchet executable) must be defined"
#endif
#ifndef RATCHET_RELIABILITY_DIR
#error "RATCHET_RELIABILITY_DIR (tests/reliability) must be defined"
#endif
#ifndef RATCHET_FIXTURE_DIR
#error "RATCHET_FIXTURE_DIR (a folder in the build tree for shared test runs) must be defined"
#endif

namespace ratchet::reliability {

namespace fs = std::filesystem;

inline const std::string kExe = RATCHET_EXE;
inline const fs::path kSourceDir = RATCHET_RELIABILITY_DIR;
inline const fs::path kCorpus = kSourceDir / "corpus";
inline const fs::path kValid = kCorpus / "valid";

// ---------------------------------------------------------------------------------------------
// Files

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

/// A fresh folder under $TMPDIR (mkdtemp), removed with everything in it at the end of the
/// scope (kept if RATCHET_KEEP_TEMP is set, for a look after a failure).
class TempDir {
public:
  explicit TempDir(const std::string& tag = "tmp") {
    const char* base = std::getenv("TMPDIR");
    std::string pattern =
        (fs::path(base && *base ? base : "/tmp") / ("ratchet-reliability-" + tag + "-XXXXXX"))
            .string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (!mkdtemp(buf.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
    path_ = buf.data();
  }
  ~TempDir() {
    if (std::getenv("RATCHET_KEEP_TEMP")) return;
    std::error_code ec;
    // The tests make folders read-only at times; give them back before removing.
    for (auto it = fs::recursive_directory_iterator(path_, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_directory(ec))
        fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

private:
  fs::path path_;
};

inline void copy_tree(const fs::path& from, const fs::path& to) {
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::copy_symlinks);
}

// ---------------------------------------------------------------------------------------------
// Folder hashes: relative path -> "dir", "link:<target>" or "file:<size>:<fnv-1a 64>"

using TreeHash = std::map<std::string, std::string>;

inline std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ULL;
  return h;
}

inline std::string hash_file(const fs::path& p) {
  const std::string bytes = read_file(p);
  char text[64];
  std::snprintf(text, sizeof text, "file:%zu:%016llx", bytes.size(),
                static_cast<unsigned long long>(fnv1a(bytes)));
  return text;
}

/// Every entry under `dir`; {"" : "absent"} if it does not exist, {"" : "file..."} if a file.
inline TreeHash hash_tree(const fs::path& dir) {
  TreeHash h;
  std::error_code ec;
  const auto st = fs::symlink_status(dir, ec);
  if (ec || !fs::exists(st)) return {{"", "absent"}};
  if (!fs::is_directory(st)) return {{"", hash_file(dir)}};
  h[""] = "dir";
  for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string rel = fs::relative(it->path(), dir).string();
    if (it->is_symlink())
      h[rel] = "link:" + fs::read_symlink(it->path()).string();
    else if (it->is_directory())
      h[rel] = "dir";
    else
      h[rel] = hash_file(it->path());
  }
  return h;
}

/// "" when equal, else one line per added, removed or changed entry.
inline std::string tree_changes(const TreeHash& before, const TreeHash& after) {
  std::string d;
  for (const auto& [k, v] : before) {
    auto it = after.find(k);
    if (it == after.end())
      d += "  removed " + (k.empty() ? "<folder>" : k) + "\n";
    else if (it->second != v)
      d += "  changed " + (k.empty() ? "<folder>" : k) + " (" + v + " -> " + it->second + ")\n";
  }
  for (const auto& [k, v] : after)
    if (!before.count(k)) d += "  added " + (k.empty() ? "<folder>" : k) + " (" + v + ")\n";
  return d;
}

// ---------------------------------------------------------------------------------------------
// Processes

/// `s` with every byte outside printable ASCII but newline written as \xNN (for test logs).
inline std::string escaped(const std::string& s) {
  std::string e;
  for (unsigned char c : s) {
    if (c == '\n' || (c >= 0x20 && c < 0x7f)) {
      e += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      e += hex;
    }
  }
  return e;
}

struct ProcessResult {
  int exit_code = -1; ///< when the process exited normally
  int signal = 0;     ///< the signal that ended it (0: it exited)
  bool timed_out = false;
  std::string out, err;
  double seconds = 0;

  bool exited() const { return signal == 0 && !timed_out; }
  /// "exit 2", "signal 11 (Segmentation fault)" or "timed out after 30 s (killed)".
  std::string status_text() const {
    if (timed_out) return "timed out after " + std::to_string(seconds) + " s (killed)";
    if (signal) return "signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    return "exit " + std::to_string(exit_code);
  }
  std::string describe() const {
    auto cut = [](const std::string& s) {
      return escaped(s.size() > 1500 ? s.substr(0, 700) + "\n[...]\n" + s.substr(s.size() - 700)
                                     : s);
    };
    return status_text() + "\n--- stdout ---\n" + cut(out) + "--- stderr ---\n" + cut(err);
  }
};

namespace detail {

inline double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

/// Read both pipes until the child closes them and exits, or kill it (SIGKILL, whole process
/// group) at the deadline.
inline ProcessResult collect(pid_t pid, int out_fd, int err_fd, double timeout_s) {
  ProcessResult r;
  const double t0 = now_s();
  int fds[2] = {out_fd, err_fd};
  std::string* sinks[2] = {&r.out, &r.err};
  bool open[2] = {true, true};
  bool killed = false;
  while (open[0] || open[1]) {
    const double left = t0 + timeout_s - now_s();
    if (left <= 0 && !killed) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
      killed = r.timed_out = true;
    }
    pollfd p[2];
    int n = 0, which[2];
    for (int k = 0; k < 2; ++k)
      if (open[k]) p[n] = {fds[k], POLLIN, 0}, which[n++] = k;
    const int ready = poll(p, n, killed ? 1000 : std::max(1, static_cast<int>(left * 1000)));
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) {
      if (killed) break; // a grandchild keeps the pipe open; give up on it
      continue;
    }
    for (int k = 0; k < n; ++k) {
      if (!(p[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[65536];
      const ssize_t got = read(p[k].fd, buf, sizeof buf);
      if (got > 0) {
        // Keep the first 4 MiB: enough for any message, bounded for a runaway writer.
        if (sinks[which[k]]->size() < (4u << 20)) sinks[which[k]]->append(buf, got);
      } else if (got == 0 || errno != EINTR) {
        open[which[k]] = false;
      }
    }
  }
  close(out_fd);
  close(err_fd);
  int status = 0;
  while (true) {
    const pid_t w = waitpid(pid, &status, r.timed_out ? 0 : WNOHANG);
    if (w == pid) break;
    if (w < 0 && errno != EINTR) break;
    if (w == 0) {
      const double left = t0 + timeout_s - now_s();
      if (left <= 0 && !killed) {
        kill(-pid, SIGKILL);
        kill(pid, SIGKILL);
        killed = r.timed_out = true;
      } else {
        usleep(2000);
      }
    }
  }
  r.seconds = now_s() - t0;
  if (WIFEXITED(status))
    r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status))
    r.signal = WTERMSIG(status);
  if (r.timed_out) r.signal = 0;
  return r;
}

[[noreturn]] inline void child_fail(const char* what) {
  const char* msg = strerror(errno);
  if (write(2, what, std::strlen(what)) < 0 || write(2, ": ", 2) < 0 ||
      write(2, msg, std::strlen(msg)) < 0 || write(2, "\n", 1) < 0) {
  }
  _exit(127);
}

/// Child side after fork: own process group, cwd, stdin from /dev/null, pipes as stdout and
/// stderr, default signal dispositions (SIGXFSZ, SIGPIPE as a plain shell would have them).
inline void child_setup(const fs::path& cwd, int out_w, int err_w) {
  setpgid(0, 0);
  for (int s : {SIGXFSZ, SIGPIPE, SIGINT, SIGTERM}) std::signal(s, SIG_DFL);
  if (!cwd.empty() && chdir(cwd.c_str()) != 0) child_fail("chdir");
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, 0);
  if (dup2(out_w, 1) < 0 || dup2(err_w, 2) < 0) child_fail("dup2");
}

} // namespace detail

struct RunOptions {
  double timeout_s = 60;
  fs::path cwd; ///< working directory of the child (empty: this process's)
};

/// Run argv (argv[0] the program) and wait for it, at most opt.timeout_s seconds.
inline ProcessResult run_process(const std::vector<std::string>& argv, const RunOptions& opt = {}) {
  int out_p[2], err_p[2];
  if (pipe2(out_p, O_CLOEXEC) != 0 || pipe2(err_p, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe failed");
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    detail::child_setup(opt.cwd, out_p[1], err_p[1]);
    execv(args[0], args.data());
    detail::child_fail("execv");
  }
  setpgid(pid, pid); // also here, against the race with the child's own call
  close(out_p[1]);
  close(err_p[1]);
  return detail::collect(pid, out_p[0], err_p[0], opt.timeout_s);
}

/// Start argv in the background (its own process group), stdout and stderr into files.
inline pid_t spawn_background(const std::vector<std::string>& argv, const fs::path& cwd,
                              const fs::path& out, const fs::path& err) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) detail::child_fail("open");
    detail::child_setup(cwd, o, e);
    execv(args[0], args.data());
    detail::child_fail("execv");
  }
  setpgid(pid, pid);
  return pid;
}

/// Whether `pid` has ended (then `status` is its wait status); does not block.
inline bool has_ended(pid_t pid, int& status) {
  while (true) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) return true;
    if (w == 0) return false;
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  }
}

/// `ratchet args...`
inline ProcessResult run_ratchet(const std::vector<std::string>& args, const RunOptions& opt = {}) {
  std::vector<std::string> argv{kExe};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv, opt);
}

/// Run f() in a forked child with stdout and stderr captured; its return value is the exit
/// code. A crash shows as a signal, a hang as a timeout, neither takes the test binary down.
/// f must not rely on threads started before the fork (OpenMP pools are not inherited).
inline ProcessResult run_in_child(const std::function<int()>& f, const RunOptions& opt = {}) {
  int out_p[2], err_p[2];
  if (pipe2(out_p, O_CLOEXEC) != 0 || pipe2(err_p, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    detail::child_setup(opt.cwd, out_p[1], err_p[1]);
    int code = 1;
    try {
      code = f();
    } catch (...) {
      code = 125; // f itself let an exception through: the caller maps exceptions first
    }
    std::fflush(stdout);
    std::fflush(stderr);
    _exit(code);
  }
  setpgid(pid, pid);
  close(out_p[1]);
  close(err_p[1]);
  return detail::collect(pid, out_p[0], err_p[0], opt.timeout_s);
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// ---------------------------------------------------------------------------------------------
// Messages

/// "" if `s` is printable UTF-8 (no control characters but newline, no C1 controls, no
/// invalid sequences), else where and what the first offending byte is.
inline std::string unprintable(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned c = b[i];
    char where[96];
    std::snprintf(where, sizeof where, "byte 0x%02x at offset %zu", c, i);
    if (c < 0x80) {
      if ((c < 0x20 && c != '\n') || c == 0x7f) return std::string("control ") + where;
      ++i;
      continue;
    }
    int len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c <= 0xdf ? 2 : 0;
    if (c > 0xf4) len = 0;
    if (len == 0 || i + len > n) return std::string("invalid UTF-8 ") + where;
    std::uint32_t cp = c & (0xff >> (len + 1));
    for (int k = 1; k < len; ++k) {
      if ((b[i + k] & 0xc0) != 0x80) return std::string("invalid UTF-8 ") + where;
      cp = (cp << 6) | (b[i + k] & 0x3f);
    }
    const std::uint32_t min_cp[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
      return std::string("invalid UTF-8 ") + where;
    if (cp >= 0x80 && cp <= 0x9f) return std::string("C1 control ") + where;
    i += len;
  }
  return "";
}

inline std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::string line;
  std::istringstream in(s);
  while (std::getline(in, line)) v.push_back(line);
  return v;
}

/// "" if stderr is one error line starting "ratchet: " (the first line), followed only by
/// notes ("note: ..." or the "(see ratchet --help)" hint), ending in a newline.
inline std::string message_shape(const std::string& err) {
  if (err.empty()) return "stderr is empty";
  if (err.back() != '\n') return "stderr does not end with a newline";
  const auto lines = lines_of(err);
  if (lines[0].rfind("ratchet: ", 0) != 0)
    return "the first stderr line does not start 'ratchet: '";
  if (lines[0].size() <= 9) return "the error line is empty";
  for (std::size_t k = 1; k < lines.size(); ++k)
    if (lines[k].rfind("note: ", 0) != 0 && lines[k] != "(see ratchet --help)")
      return "stderr line " + std::to_string(k + 1) + " is neither the error nor a note: '" +
             lines[k].substr(0, 120) + "'";
  return "";
}

// ---------------------------------------------------------------------------------------------
// Runs

/// The arguments of a tiny DEM run (1 section, 100 grains, soft contacts, no settling, about
/// 0.1 cycle, frequent checkpoints and snapshots, 1 thread): about a second.
inline std::vector<std::string> tiny_dem_args(const fs::path& out_dir) {
  return {"dem",
          (kValid / "tiny_dem.prm").string(),
          "--output-dir",
          out_dir.string(),
          "--quiet",
          "--threads",
          "1"};
}

/// A completed tiny run with its last checkpoint, made once for all test processes of this
/// build (ctest runs each test in its own process) under RATCHET_FIXTURE_DIR, keyed by the
/// executable and the case; copy it before changing anything. Throws if the run fails.
inline fs::path tiny_run_folder() {
  static const fs::path folder = [] {
    const fs::path root = RATCHET_FIXTURE_DIR;
    const std::string key_text =
        read_file(kValid / "tiny_dem.prm") + "|" + std::to_string(fs::file_size(kExe)) + "|" +
        std::to_string(fs::last_write_time(kExe).time_since_epoch().count());
    char key[32];
    std::snprintf(key, sizeof key, "tiny-run-%016llx",
                  static_cast<unsigned long long>(fnv1a(key_text)));
    const fs::path done = root / key;
    if (fs::exists(done / "run" / "checkpoint.bin")) return done / "run";
    fs::create_directories(root);
    for (const auto& e : fs::directory_iterator(root)) // runs of an older executable
      if (e.path().filename().string().rfind("tiny-run-", 0) == 0 && e.path() != done)
        fs::remove_all(e.path());
    std::string pattern = (root / "making-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed under " + root.string());
    const fs::path making = pattern;
    const ProcessResult made = run_ratchet(tiny_dem_args(making / "run"), {120, making});
    if (!made.exited() || made.exit_code != 0 || !fs::exists(making / "run" / "checkpoint.bin")) {
      fs::remove_all(making);
      throw std::runtime_error("the tiny reference run failed: " + made.describe());
    }
    // Publish whole; if another process was quicker, use its identical run.
    std::error_code ec;
    fs::rename(making, done, ec);
    if (ec) fs::remove_all(making);
    return done / "run";
  }();
  return folder;
}

/// Byte offsets into a file's content, chosen by `rng` uniformly.
template <class Rng> std::size_t pick(Rng& rng, std::size_t n) {
  return n == 0 ? 0 : static_cast<std::size_t>(rng() % n);
}

/// The seed of a randomised test: the environment variable `name` if set, else `fallback`.
/// Printed, so that a failure can be replayed.
inline std::uint64_t test_seed(const char* name, std::uint64_t fallback) {
  std::uint64_t seed = fallback;
  if (const char* s = std::getenv(name); s && *s) seed = std::strtoull(s, nullptr, 0);
  std::printf("[ seed     ] %s=%llu\n", name, static_cast<unsigned long long>(seed));
  std::fflush(stdout);
  return seed;
}

} // namespace ratchet::reliability
