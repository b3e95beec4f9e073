// SPDX-License-Identifier: MIT
// HDF5 snapshots round-trip exactly, so a run can continue from another run's snapshot, and the
// written files are complete (no temporary left behind).
#include "coupling/io/hdf5_output.h"

#include <filesystem>
#include <gtest/gtest.h>

namespace ratchet::io {
namespace {

TEST(Hdf5Output, SnapshotRoundTripsExactly) {
  dem::SpeciesParameters sp;
  dem::GrainStore g;
  g.add(sp, dem::small, 0.25, 1.5, 0.5, 0.1, -0.2, 0.3);
  g.add(sp, dem::big, -1.0 / 3.0, 7.0, 2.1, 0.0, 1e-17, -4.0);
  g.wx[1] = 0.7;
  const std::string path = ::testing::TempDir() + "/ratchet_snapshot.h5";
  write_snapshot(path, g, 12.5, 0.5);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_EQ(read_snapshot_size(path), 2u);
  EXPECT_EQ(read_snapshot_time(path), 12.5);
  dem::GrainStore r;
  read_snapshot(path, sp, r);
  ASSERT_EQ(r.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    for (auto m : {&dem::GrainStore::x, &dem::GrainStore::y, &dem::GrainStore::z,
                   &dem::GrainStore::vx, &dem::GrainStore::vy, &dem::GrainStore::vz})
      EXPECT_EQ((r.*m)[i], (g.*m)[i]);
    EXPECT_EQ(r.species[i], g.species[i]);
  }
  EXPECT_EQ(r.wx[1], 0.7);
}

TEST(Hdf5Output, ForeignDiameterIsRejected) {
  dem::SpeciesParameters sp;
  dem::GrainStore g;
  g.add(sp, dem::big, 0, 1, 1);
  const std::string path = ::testing::TempDir() + "/ratchet_snapshot_sr.h5";
  write_snapshot(path, g, 0, 0);
  sp.size_ratio = 1.2; // the reader's mixture has other big grains
  dem::GrainStore r;
  EXPECT_THROW(read_snapshot(path, sp, r), std::runtime_error);
  EXPECT_THROW(read_snapshot(path + ".missing", sp, r), std::runtime_error);
}

} // namespace
} // namespace ratchet::io
