// SPDX-License-Identifier: MIT
// kill -9 at random moments, during time steps and during checkpoint and snapshot writes, then
// `ratchet dem --resume --output-dir DIR` (or, killed before the first checkpoint, a fresh start
// with --force) until the run completes: the results are bit for bit those of an uninterrupted
// run. RATCHET_KILL_SEED=N replays the kill schedule (the moments hit still depend on timing).
#include "tests/reliability/reliability_support.h"

#include <hdf5.h>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

namespace ratchet::reliability {
namespace {

/// Every dataset (name -> dimensions and raw native bytes) and root attribute of an HDF5 file.
std::map<std::string, std::string> read_h5(const fs::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::map<std::string, std::string> items;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot open " + path.string() + " with HDF5");
  auto read_group = [&](auto&& self, hid_t group, const std::string& prefix) -> void {
    H5G_info_t info;
    if (H5Gget_info(group, &info) < 0) throw std::runtime_error("H5Gget_info " + prefix);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char name[512];
      if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name,
                             H5P_DEFAULT) < 0)
        throw std::runtime_error("H5Lget_name_by_idx in " + prefix);
      const std::string full = prefix + "/" + name;
      const hid_t d = H5Dopen2(group, name, H5P_DEFAULT);
      if (d < 0) {
        const hid_t g = H5Gopen2(group, name, H5P_DEFAULT);
        if (g < 0) throw std::runtime_error(full + " is neither a dataset nor a group");
        self(self, g, full);
        H5Gclose(g);
        continue;
      }
      const hid_t type = H5Dget_type(d), space = H5Dget_space(d);
      const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
      const int rank = H5Sget_simple_extent_ndims(space);
      std::vector<hsize_t> dims(std::max(rank, 0));
      if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
      std::string value = "class " + std::to_string(H5Tget_class(type)) + " dims";
      for (auto n : dims) value += " " + std::to_string(n);
      const std::size_t bytes =
          static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(native);
      std::string buf(bytes, '\0');
      if (bytes > 0 && H5Dread(d, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
        throw std::runtime_error("cannot read " + full);
      items[full] = value + "\n" + buf;
      H5Tclose(native), H5Tclose(type), H5Sclose(space), H5Dclose(d);
    }
  };
  read_group(read_group, file, "");
  const int attributes = H5Aget_num_attrs(file);
  for (int k = 0; k < attributes; ++k) {
    const hid_t a =
        H5Aopen_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT, H5P_DEFAULT);
    char name[256];
    H5Aget_name(a, sizeof name, name);
    const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
    const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
    std::string buf(
        static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)) * H5Tget_size(native), '\0');
    if (H5Aread(a, native, buf.data()) < 0)
      throw std::runtime_error(std::string("attribute ") + name);
    items[std::string("@") + name] = buf;
    H5Tclose(native), H5Tclose(type), H5Sclose(space), H5Aclose(a);
  }
  H5Fclose(file);
  return items;
}

/// "" if both files hold the same datasets and attributes, bit for bit.
std::string h5_differences(const fs::path& a, const fs::path& b) {
  const auto x = read_h5(a), y = read_h5(b);
  std::string d;
  for (const auto& [k, v] : x) {
    auto it = y.find(k);
    if (it == y.end())
      d += "  " + k + " missing\n";
    else if (it->second != v)
      d += "  " + k + " differs\n";
  }
  for (const auto& [k, v] : y)
    if (!x.count(k)) d += "  " + k + " is extra\n";
  return d;
}

std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec; // files come and go while the run writes
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().filename().string().find(".tmp") != std::string::npos)
      found.push_back(it->path());
  return found;
}

/// The temporary files under `dir` with their sizes and times: a change means a write.
std::map<std::string, std::string> temporaries_state(const fs::path& dir) {
  std::map<std::string, std::string> state;
  for (const auto& p : temporaries(dir)) {
    std::error_code ec;
    const auto size = fs::file_size(p, ec);
    const auto time = fs::last_write_time(p, ec).time_since_epoch().count();
    state[p.string()] = std::to_string(size) + "@" + std::to_string(time);
  }
  return state;
}

/// Lines of a file (0 if it does not exist).
std::size_t rows(const fs::path& p) {
  if (!fs::exists(p)) return 0;
  const std::string text = read_file(p);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::vector<std::string> run_args(const fs::path& dir) {
  return {kExe,           "dem",        (kValid / "kill_dem.prm").string(),
          "--output-dir", dir.string(), "--quiet",
          "--threads",    "1"};
}

// A kill after the checkpoint a finished run leaves at its end, but before its results are all
// written: the resume has no step left to take (the checkpoint lies up to half a step past
// run/cycles) and writes the same results again.
TEST(KillResume, AResumeFromTheFinalCheckpointWritesTheSameResults) {
  TempDir tmp("kill-final");
  const fs::path cwd = tmp / "cwd", ref = tmp / "reference", run = tmp / "resumed";
  fs::create_directories(cwd);
  const ProcessResult r = run_process(run_args(ref), {120, cwd});
  ASSERT_TRUE(r.exited() && r.exit_code == 0) << r.describe();
  ASSERT_TRUE(fs::exists(ref / "checkpoint.bin"));
  fs::copy(ref, run, fs::copy_options::recursive);
  fs::remove(run / "time_series.csv");
  fs::remove(run / "summary.json");
  const ProcessResult again =
      run_process({kExe, "dem", "--resume", "--output-dir", run.string(), "--quiet"}, {120, cwd});
  ASSERT_TRUE(again.exited() && again.exit_code == 0) << again.describe();
  EXPECT_EQ(read_file(run / "time_series.csv"), read_file(ref / "time_series.csv"));
  const auto physics_of = [](const fs::path& dir) {
    nlohmann::json j = nlohmann::json::parse(read_file(dir / "summary.json"));
    for (const char* key :
         {"wall_seconds", "particle_steps_per_second", "stage_seconds", "resumed", "warnings"})
      j.erase(key);
    return j;
  };
  EXPECT_EQ(physics_of(run), physics_of(ref)) << "summary.json differs beyond its timings";
}

TEST(KillResume, ResultsAreThoseOfAnUninterruptedRun) {
  const std::uint64_t seed = test_seed("RATCHET_KILL_SEED", std::random_device{}());
  std::mt19937_64 rng(seed);
  TempDir tmp("kill");
  const fs::path cwd = tmp / "cwd", ref = tmp / "reference", run = tmp / "killed",
                 logs = tmp / "logs";
  fs::create_directories(cwd);
  fs::create_directories(logs);

  const double t0 = detail::now_s();
  const ProcessResult r = run_process(run_args(ref), {120, cwd});
  ASSERT_TRUE(r.exited() && r.exit_code == 0) << r.describe();
  const double uninterrupted = detail::now_s() - t0;
  std::printf("[ kill     ] uninterrupted run: %.2f s\n", uninterrupted);

  const std::size_t reference_rows = rows(ref / "time_series.csv");
  ASSERT_GT(reference_rows, 10u);

  // The interrupted run: kill -9 until max_kills kills, then let it finish.
  const int max_kills = 8;
  int kills = 0, during_writes = 0, fresh_starts = 0;
  std::string history;
  for (int attempt = 0;; ++attempt) {
    ASSERT_LT(attempt, 3 * max_kills) << "the run never completes:\n" << history;
    const bool resume = fs::exists(run / "checkpoint.bin");
    std::vector<std::string> argv =
        resume ? std::vector<std::string>{kExe,           "dem",        "--resume",
                                          "--output-dir", run.string(), "--quiet"}
               : run_args(run);
    if (!resume && fs::exists(run)) argv.push_back("--force"), ++fresh_starts;
    const fs::path out = logs / ("attempt" + std::to_string(attempt) + ".out");
    const fs::path err = logs / ("attempt" + std::to_string(attempt) + ".err");
    const auto temporaries_before = temporaries_state(run); // left by an earlier kill
    const pid_t pid = spawn_background(argv, cwd, out, err);
    const double start = detail::now_s();

    // Half the kills at a random moment; half at the first write (a temporary file appears or
    // grows) after a random moment, most often a checkpoint's, the more frequent write.
    const bool kill_now = kills < max_kills;
    const bool at_write = kill_now && rng() % 2 == 1;
    // A moment within what is left to do: the share of the series already written (at each
    // checkpoint) tells how far the run got.
    const double left =
        1.0 - std::min(1.0, static_cast<double>(rows(run / "time_series.csv")) / reference_rows);
    const double delay = 0.05 + std::uniform_real_distribution<double>(0, 1)(rng) *
                                    (0.2 + 0.7 * left) * uninterrupted;
    const double give_up = delay + (at_write ? 0.5 * uninterrupted : 0.0);
    int status = 0;
    bool killed = false;
    std::string written; // the temporary file the kill caught
    while (!has_ended(pid, status)) {
      const double t = detail::now_s() - start;
      if (kill_now && at_write && t >= delay) {
        const auto now = temporaries_state(run);
        for (const auto& [path, state] : now) {
          const auto it = temporaries_before.find(path);
          if (it == temporaries_before.end() || it->second != state)
            written = fs::path(path).filename().string();
        }
      }
      if (kill_now && (t >= give_up || !written.empty())) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        killed = true;
        break;
      }
      if (t > 120) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        FAIL() << "attempt " << attempt << " hangs:\n" << history;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(at_write && t >= delay ? 50 : 1000));
    }
    char line[300];
    std::snprintf(line, sizeof line, "  attempt %d: %s, %s after %.3f s%s%s\n", attempt,
                  resume ? "--resume" : "fresh start", killed ? "killed" : "ended",
                  detail::now_s() - start, written.empty() ? "" : " while writing ",
                  written.c_str());
    history += line;
    if (killed) {
      ++kills, during_writes += !written.empty();
      continue;
    }
    ASSERT_TRUE(WIFEXITED(status))
        << "attempt " << attempt << " ended by signal " << WTERMSIG(status) << ":\n"
        << history << read_file(err);
    ASSERT_EQ(WEXITSTATUS(status), 0) << "attempt " << attempt << ":\n"
                                      << history << "stderr: " << read_file(err);
    break;
  }
  std::printf("[ kill     ] %d kills (%d during a write), %d fresh starts:\n%s", kills,
              during_writes, fresh_starts, history.c_str());

  // Bit for bit: the series, the XDMF index and every snapshot.
  EXPECT_EQ(read_file(run / "time_series.csv"), read_file(ref / "time_series.csv"))
      << "time_series.csv differs from the uninterrupted run's";
  EXPECT_EQ(read_file(run / "particles.xdmf"), read_file(ref / "particles.xdmf"))
      << "particles.xdmf differs from the uninterrupted run's";
  std::set<std::string> ref_snaps, run_snaps;
  for (const auto& e : fs::directory_iterator(ref / "particles"))
    ref_snaps.insert(e.path().filename().string());
  for (const auto& e : fs::directory_iterator(run / "particles"))
    if (e.path().filename().string().find(".tmp") == std::string::npos)
      run_snaps.insert(e.path().filename().string());
  EXPECT_EQ(run_snaps, ref_snaps) << "the snapshot files differ";
  ASSERT_FALSE(ref_snaps.empty());
  for (const auto& name : ref_snaps) {
    if (!run_snaps.count(name)) continue;
    std::string d;
    try {
      d = h5_differences(ref / "particles" / name, run / "particles" / name);
    } catch (const std::exception& e) {
      d = e.what();
    }
    EXPECT_EQ(d, "") << "particles/" << name << (name == *ref_snaps.rbegin() ? " (final)" : "");
  }
  // The summary of the resumed run is as complete as the uninterrupted one's: everything but
  // wall-clock times and the resumed flag agrees exactly (settling block, list builds included).
  auto physics_of = [](const fs::path& dir) {
    nlohmann::json j = nlohmann::json::parse(read_file(dir / "summary.json"));
    for (const char* key :
         {"wall_seconds", "particle_steps_per_second", "stage_seconds", "resumed", "warnings"})
      j.erase(key);
    return j;
  };
  EXPECT_EQ(physics_of(run), physics_of(ref)) << "summary.json differs beyond its timings";
  // Nothing half-written is left behind or counted as a result.
  std::string manifest =
      fs::exists(run / ".ratchet-manifest") ? read_file(run / ".ratchet-manifest") : std::string();
  EXPECT_EQ(manifest.find(".tmp"), std::string::npos) << ".ratchet-manifest:\n" << manifest;
  std::string left;
  for (const auto& p : temporaries(run)) left += "  " + fs::relative(p, run).string() + "\n";
  EXPECT_EQ(left, "") << "temporary files left in the completed run";
}

} // namespace
} // namespace ratchet::reliability
