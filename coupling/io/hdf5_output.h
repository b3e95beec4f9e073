// SPDX-License-Identifier: MIT
#pragma once
// HDF5 particle snapshots (with an XDMF index for ParaView) and time series. Every file is
// written under a temporary name and renamed, so a killed run never leaves half a file.

#include "dem/dem_system.h"
#include "dem/run.h"

#include <string>
#include <utility>
#include <vector>

namespace ratchet::io {

/// One file: /position, /velocity, /angular_velocity (N x 3), /radius, /species, /id,
/// /connectivity (N), attributes time and cycle.
void write_snapshot(const std::string& path, const dem::GrainStore& g, double time, double cycle);
/// Append the grains of a snapshot (or of any file with numeric /position, /velocity (N x 3) and
/// /radius (N), optionally /angular_velocity (N x 3)) to g. Every error is a
/// std::runtime_error that names the file and what is wrong (missing dataset, wrong type or
/// shape, lengths that differ, a size the file cannot hold, a foreign diameter, a non-finite
/// value); g is then unchanged. The HDF5 library prints nothing.
void read_snapshot(const std::string& path, const dem::SpeciesParameters& sp, dem::GrainStore& g);
/// The `time` attribute of a snapshot; errors as read_snapshot.
double read_snapshot_time(const std::string& path);
/// Number of grains (rows of /radius), without reading the values; errors as read_snapshot.
std::size_t read_snapshot_size(const std::string& path);

/// /columns (names, comma-separated attribute) and one dataset per column under /series.
void write_time_series_h5(const std::string& path, const dem::TimeSeries& series);
/// A table (one dataset per column under /table, the names as attribute `columns`) with string
/// attributes on the file: the calibration's closures and their provenance.
void write_table_h5(const std::string& path,
                    const std::vector<std::pair<std::string, std::string>>& attributes,
                    const dem::TimeSeries& table);
/// The named columns of a file written by write_time_series_h5 (in the order asked for); errors
/// name the file and the missing or malformed column.
dem::TimeSeries read_time_series_h5(const std::string& path,
                                    const std::vector<std::string>& columns);
/// CSV with a header line.
void write_time_series_csv(const std::string& path, const dem::TimeSeries& series);

/// Temporal collection of snapshots in one XDMF file, in time order with one grid per time
/// (ParaView merges two grids at one time into one multiblock frame). Times are written with
/// all 17 significant digits, so each equals its snapshot's `time` attribute exactly.
class XdmfIndex {
public:
  struct Entry {
    std::string file; ///< relative to the XDMF file
    double time;
    std::size_t grains;
  };
  /// Insert in time order; an entry at the time of an existing one replaces it (a snapshot
  /// rewritten after --resume). Throws std::invalid_argument for a non-finite time.
  void add(Entry e);
  void write(const std::string& path) const;
  std::size_t size() const { return entries_.size(); }
  const std::vector<Entry>& entries() const { return entries_; }

private:
  std::vector<Entry> entries_;
};

} // namespace ratchet::io
