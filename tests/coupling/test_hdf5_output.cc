// SPDX-License-Identifier: MIT
// HDF5 snapshots round-trip exactly, so a run can continue from another run's snapshot, and the
// written files are complete (no temporary left behind). Reading a damaged or foreign file
// (an `initial state/source = hdf5` state) fails with a message naming the file and the fault.
#include "coupling/io/hdf5_output.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <limits>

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

TEST(Hdf5Output, ReadingAppendsWithEachGrainsOwnSpin) {
  // Read into a store that already holds a grain: the file's grains follow it, each with its
  // own angular velocity (not written over the grains already there).
  dem::SpeciesParameters sp;
  dem::GrainStore g;
  g.add(sp, dem::small, 0, 1, 0.5);
  g.add(sp, dem::big, 0, 3, 0.7);
  g.wz[0] = 2.0, g.wz[1] = -3.0;
  const std::string path = ::testing::TempDir() + "/ratchet_snapshot_append.h5";
  write_snapshot(path, g, 1.0, 0);
  dem::GrainStore r;
  r.add(sp, dem::small, 5, 5, 0.5);
  read_snapshot(path, sp, r);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.wz[0], 0.0);
  EXPECT_EQ(r.wz[1], 2.0);
  EXPECT_EQ(r.wz[2], -3.0);
  EXPECT_EQ(r.y[2], 3.0);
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

// ----- Reading errors: each names the file, says what is wrong, and HDF5 prints nothing -----

/// An HDF5 file written by `fill` (the C API, as a foreign tool would write it).
template <class F> std::string foreign_file(const std::string& name, F fill) {
  const std::string path = ::testing::TempDir() + "/ratchet_foreign_" + name + ".h5";
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  fill(f);
  H5Fclose(f);
  return path;
}

/// A dataset of doubles with the given extent; values written only if `data` is given.
void dataset(hid_t f, const char* name, std::vector<hsize_t> dims, const double* data = nullptr,
             hid_t type = H5T_NATIVE_DOUBLE) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  ASSERT_GE(space, 0) << name;
  const hid_t set = H5Dcreate2(f, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(set, 0) << name;
  if (data) H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(set);
  H5Sclose(space);
}

/// The three grains' datasets of a valid snapshot, except those named in `skip`.
void valid_grains(hid_t f, const std::string& skip = "") {
  const double xyz[9] = {0, 1, 0.5, 0, 2, 0.5, 0, 3, 0.5}, r[3] = {0.5, 0.5, 0.5};
  for (const char* name : {"position", "velocity"})
    if (skip.find(name) == std::string::npos) dataset(f, name, {3, 3}, xyz);
  if (skip.find("radius") == std::string::npos) dataset(f, "radius", {3}, r);
}

/// Runs `read`, expects a std::runtime_error whose message names `path` and contains `what`,
/// and that nothing was printed to stderr (where the HDF5 library prints its error stack).
template <class F> void expect_error(F read, const std::string& path, const std::string& what) {
  ::testing::internal::CaptureStderr();
  std::string message;
  try {
    read();
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find(path), std::string::npos) << "message without the file: " << message;
  EXPECT_NE(message.find(what), std::string::npos) << "message: " << message;
  EXPECT_EQ(printed, "") << "printed to the terminal";
}

TEST(Hdf5Reading, EveryErrorNamesTheFileAndHdf5PrintsNothing) {
  const dem::SpeciesParameters sp;
  dem::GrainStore g;
  g.add(sp, dem::small, 0, 5, 0.5); // a rejected file leaves what g held
  auto all_three = [&](const std::string& path, const std::string& what) {
    SCOPED_TRACE(path + ": " + what);
    // The size and the time first: they are what --resume reads before anything else.
    expect_error([&] { read_snapshot_time(path); }, path, what);
    expect_error([&] { read_snapshot_size(path); }, path, what);
    expect_error([&] { read_snapshot(path, sp, g); }, path, what);
  };
  const std::string missing = ::testing::TempDir() + "/ratchet_no_such_snapshot.h5";
  all_three(missing, "no such file");
  const std::string text = ::testing::TempDir() + "/ratchet_not_hdf5.h5";
  std::ofstream(text) << "x, y, z\n";
  all_three(text, "not an HDF5 file");

  // No /radius (the size), no time attribute, no /position.
  const std::string empty = foreign_file("empty", [](hid_t) {});
  expect_error([&] { read_snapshot_size(empty); }, empty, "no dataset /radius");
  expect_error([&] { read_snapshot_time(empty); }, empty, "no attribute time");
  expect_error([&] { read_snapshot(empty, sp, g); }, empty, "no dataset /position");

  struct Case {
    std::string name, what;
    std::function<void(hid_t)> fill;
  };
  const double values[12] = {};
  const std::vector<Case> shapes{
      {"position_n_by_2", "shape (3 x 2), expected (N x 3)",
       [&](hid_t f) {
         valid_grains(f, "position");
         dataset(f, "position", {3, 2}, values);
       }},
      {"position_rank_3", "3 dimensions, expected shape (N x 3)",
       [&](hid_t f) {
         valid_grains(f, "position");
         dataset(f, "position", {1, 3, 3}, values);
       }},
      {"radius_n_by_3", "/radius has shape (3 x 3), expected (N)",
       [&](hid_t f) {
         valid_grains(f, "radius");
         dataset(f, "radius", {3, 3}, values);
       }},
      {"radius_scalar", "/radius has 0 dimensions",
       [&](hid_t f) {
         valid_grains(f, "radius");
         const hid_t space = H5Screate(H5S_SCALAR);
         H5Dclose(H5Dcreate2(f, "radius", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT,
                             H5P_DEFAULT));
         H5Sclose(space);
       }},
      {"velocity_strings", "/velocity holds strings, expected numbers",
       [&](hid_t f) {
         valid_grains(f, "velocity");
         const hid_t type = H5Tcopy(H5T_C_S1);
         H5Tset_size(type, 8);
         dataset(f, "velocity", {3, 3}, nullptr, type);
         H5Tclose(type);
       }},
      {"lengths_differ", "datasets differ in length (position 3, velocity 3, radius 2)",
       [&](hid_t f) {
         valid_grains(f, "radius");
         dataset(f, "radius", {2}, values);
       }},
      {"radius_group", "/radius cannot be opened (not a dataset?)",
       [&](hid_t f) {
         valid_grains(f, "radius");
         H5Gclose(H5Gcreate2(f, "radius", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
       }},
  };
  for (const auto& c : shapes) {
    SCOPED_TRACE(c.name);
    const std::string path = foreign_file(c.name, c.fill);
    expect_error([&] { read_snapshot(path, sp, g); }, path, c.what);
  }
  // The size reads /radius alone: its shape and type are checked there too.
  const std::string radius_n_by_3 = foreign_file("radius_n_by_3", shapes[2].fill);
  expect_error([&] { read_snapshot_size(radius_n_by_3); }, radius_n_by_3, "expected (N)");

  // The time attribute: not a number, or not one value.
  const std::string string_time = foreign_file("string_time", [](hid_t f) {
    const hid_t type = H5Tcopy(H5T_C_S1), space = H5Screate(H5S_SCALAR);
    H5Tset_size(type, 4);
    const hid_t a = H5Acreate2(f, "time", type, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, type, "abc");
    H5Aclose(a), H5Sclose(space), H5Tclose(type);
  });
  expect_error([&] { read_snapshot_time(string_time); }, string_time,
               "attribute time holds strings, expected a number");
  const std::string two_times = foreign_file("two_times", [](hid_t f) {
    const hsize_t two = 2;
    const double t[2] = {1, 2};
    const hid_t space = H5Screate_simple(1, &two, nullptr);
    const hid_t a = H5Acreate2(f, "time", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_DOUBLE, t);
    H5Aclose(a), H5Sclose(space);
  });
  expect_error([&] { read_snapshot_time(two_times); }, two_times,
               "attribute time holds 2 values, expected one");

  // A foreign diameter and a non-finite position, found before any grain is added.
  const std::string nan_position = foreign_file("nan_position", [](hid_t f) {
    valid_grains(f, "position");
    double xyz[9] = {0, 1, 0.5, 0, 2, 0.5, 0, 3, 0.5};
    xyz[4] = std::numeric_limits<double>::quiet_NaN();
    dataset(f, "position", {3, 3}, xyz);
  });
  expect_error([&] { read_snapshot(nan_position, sp, g); }, nan_position,
               "grain 1 has a non-finite position or velocity");
  EXPECT_EQ(g.size(), 1u) << "a rejected file added grains";
}

TEST(Hdf5Reading, AHugeOrNegativeDeclaredSizeIsAnErrorNamingTheFile) {
  // A damaged or foreign file may declare any extent. Values never written take no space on
  // disk, so the file is tiny; reading must not try to allocate 2^40 x 3 doubles (bad_alloc,
  // without the file's name). HDF5 extents are unsigned: a negative count written by a foreign
  // tool arrives as a number above 2^63, past the same bound (HDF5 1.10 refuses to create such
  // a dataset, so it is not constructed here). The count alone (read_snapshot_size) is checked
  // as well.
  const dem::SpeciesParameters sp;
  dem::GrainStore g;
  const hsize_t huge = hsize_t{1} << 40;
  const std::string declared = foreign_file("huge", [&](hid_t f) {
    dataset(f, "position", {huge, 3});
    dataset(f, "velocity", {huge, 3});
    dataset(f, "radius", {huge});
  });
  // More grains than the int32 ids of a snapshot can number: refused before any allocation.
  expect_error([&] { read_snapshot(declared, sp, g); }, declared,
               "/position declares 1099511627776 rows, more than the 2147483647 grains");
  expect_error([&] { read_snapshot_size(declared); }, declared,
               "/radius declares 1099511627776 rows, more than the 2147483647 grains");
  // Within the grain bound but larger than the file: 10^6 rows of 3 doubles (24 MB) declared
  // in a file of a few kB.
  const std::string sparse = foreign_file("sparse", [&](hid_t f) {
    dataset(f, "position", {1000000, 3});
    dataset(f, "velocity", {1000000, 3});
    dataset(f, "radius", {1000000});
  });
  expect_error([&] { read_snapshot(sparse, sp, g); }, sparse,
               "/position declares 1000000 rows (24000000 bytes), more than the file's");
  EXPECT_EQ(g.size(), 0u);
}

TEST(Hdf5Reading, TheLibrarysErrorPrintingIsRestoredAfterReading) {
  // Reading silences HDF5 only while it reads: a later failure elsewhere still prints.
  H5E_auto2_t before = nullptr, after = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &before, &data);
  ASSERT_NE(before, nullptr) << "HDF5 prints its errors by default";
  EXPECT_THROW(read_snapshot_time(::testing::TempDir() + "/ratchet_no_such.h5"),
               std::runtime_error);
  H5Eget_auto2(H5E_DEFAULT, &after, &data);
  EXPECT_EQ(after, before);
}

} // namespace
} // namespace ratchet::io
