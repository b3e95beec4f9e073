// SPDX-License-Identifier: MIT
// Reproducibility: a seed fixes the bed, repeated runs agree bit for bit, and a run resumed
// from a checkpoint repeats the uninterrupted run bit for bit (same thread count).
#include "coupling/base/atomic_file.h"
#include "dem/checkpoint.h"
#include "dem/initial_state.h"
#include "dem/run.h"
#include "tests/dem/test_support.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <gtest/gtest.h>
#include <iterator>
#include <string>

namespace ratchet::dem {
namespace {

struct Case {
  ChannelParameters channel;
  SpeciesParameters species;
  ContactParameters contact;
  IntegrationParameters integration;
  ShakingParameters shaking;
  InitialStateParameters initial;
  RunParameters run;
  DiagnosticsParameters diagnostics;
  Case() {
    channel.sections = 1;
    species.small_count = 80, species.big_count = 30;
    initial.settle_max_time = 3;
    run.cycles = 0.06;
    run.checkpoint_interval = 0.02;
    run.snapshot_interval = 0;
    run.progress_interval = 1e9;
    diagnostics.samples_per_cycle = 200;
    diagnostics.energy = true;
    diagnostics.pressure = true;
    diagnostics.transport = true; // per-grain memory the checkpoint must carry
    integration.threads = 2;      // the cross-thread force path must reproduce too
  }
};

/// Records the first checkpoint it is offered.
class CheckpointOnce : public RunObserver {
public:
  explicit CheckpointOnce(std::string path) : path_(std::move(path)) {}
  void on_checkpoint(const DemSystem& s, const ShakingRun& r) override {
    if (written_) return;
    write_checkpoint(path_, s, r.state(), "grains/small count = 80\n");
    written_ = true;
  }
  bool written_ = false;

private:
  std::string path_;
};

/// Bit-for-bit equality of time series rows (an undefined value, NaN, equals itself).
bool same_bits(const std::vector<std::vector<double>>& a,
               const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].size() != b[k].size() ||
        std::memcmp(a[k].data(), b[k].data(), a[k].size() * sizeof(double)) != 0)
      return false;
  return true;
}

/// Positions and velocities in id order, for exact comparison.
std::vector<double> state_by_id(const GrainStore& g) {
  std::vector<double> s(6 * g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::size_t k = 6 * g.id[i];
    s[k] = g.x[i], s[k + 1] = g.y[i], s[k + 2] = g.z[i];
    s[k + 3] = g.vx[i], s[k + 4] = g.vy[i], s[k + 5] = g.vz[i];
  }
  return s;
}

struct Outcome {
  std::vector<double> state;
  TimeSeries series;
  EnergyLedger ledger;
};

Outcome run_case(const Case& c, RunObserver& observer) {
  ChannelGeometry geo(c.channel);
  DemSystem sys(c.species, c.contact, geo, c.integration, c.shaking);
  insert_random(sys, c.species, c.initial);
  sys.prepare();
  settle(sys, c.initial);
  ShakingRun run(sys, c.run, c.diagnostics, observer);
  run.start();
  run.run();
  return {state_by_id(sys.grains()), run.state().series, sys.ledger};
}

TEST(Determinism, SeedFixesTheInsertedBed) {
  Case c;
  ChannelGeometry geo(c.channel);
  auto bed = [&](int seed) {
    DemSystem sys(c.species, c.contact, geo, c.integration, c.shaking);
    InitialStateParameters p = c.initial;
    p.seed = seed;
    insert_random(sys, c.species, p);
    return state_by_id(sys.grains());
  };
  EXPECT_EQ(bed(3), bed(3));
  EXPECT_NE(bed(3), bed(4));
}

TEST(Determinism, RepeatedRunsAgreeBitForBit) {
  Case c;
  RunObserver quiet;
  const auto a = run_case(c, quiet), b = run_case(c, quiet);
  EXPECT_EQ(a.state, b.state);
  EXPECT_TRUE(same_bits(a.series.rows, b.series.rows));
}

TEST(Determinism, ResumeReproducesTheUninterruptedRun) {
  Case c;
  const std::string path = ::testing::TempDir() + "/ratchet_checkpoint.bin";
  std::remove(path.c_str());
  CheckpointOnce saver(path);
  const Outcome full = run_case(c, saver);
  ASSERT_TRUE(saver.written_);

  ChannelGeometry geo(c.channel);
  DemSystem sys(c.species, c.contact, geo, c.integration, c.shaking);
  RunObserver quiet;
  ShakingRun run(sys, c.run, c.diagnostics, quiet);
  run.resume(restore_checkpoint(read_checkpoint(path), sys));
  sys.rebuild();
  EXPECT_LT(run.state().shaking_step, run.total_steps());
  run.run();
  EXPECT_EQ(state_by_id(sys.grains()), full.state);
  EXPECT_TRUE(same_bits(run.state().series.rows, full.series.rows));
  EXPECT_EQ(sys.ledger.dissipated, full.ledger.dissipated);
  EXPECT_EQ(sys.ledger.wall_work, full.ledger.wall_work);
}

TEST(Determinism, CorruptCheckpointIsRejected) {
  const std::string path = ::testing::TempDir() + "/ratchet_bad_checkpoint.bin";
  write_file_atomically(path, "RATCHET-CHECKPOINT-2 but then nothing useful");
  EXPECT_THROW(read_checkpoint(path), std::runtime_error);
  EXPECT_THROW(read_checkpoint(path + ".missing"), std::runtime_error);
}

/// Reads a file's bytes.
std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The CRC-32 detects every single-bit error and every truncation changes the stored length, so
// each altered copy must be rejected, naming the file, before anything is restored.
TEST(Determinism, AlteredCheckpointIsRejectedWithItsName) {
  Case c;
  const std::string path = ::testing::TempDir() + "/ratchet_good_checkpoint.bin";
  std::remove(path.c_str());
  CheckpointOnce saver(path);
  run_case(c, saver);
  const std::string good = bytes_of(path);
  EXPECT_NO_THROW(read_checkpoint(path));
  const std::string bad = ::testing::TempDir() + "/ratchet_altered_checkpoint.bin";
  auto rejected = [&](const std::string& bytes) {
    write_file_atomically(bad, bytes);
    try {
      read_checkpoint(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what()).find(bad) != std::string::npos;
    }
    return false;
  };
  for (std::size_t at = 0; at < good.size(); at += 1 + good.size() / 97) {
    std::string flipped = good;
    flipped[at] = static_cast<char>(flipped[at] ^ (1 << (at % 8)));
    EXPECT_TRUE(rejected(flipped)) << "bit flip at byte " << at;
    EXPECT_TRUE(rejected(good.substr(0, at))) << "truncated to " << at << " bytes";
  }
  EXPECT_TRUE(rejected(good + "x"));
}

} // namespace
} // namespace ratchet::dem
