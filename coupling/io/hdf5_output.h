// SPDX-License-Identifier: MIT
#pragma once
// HDF5 particle snapshots (with an XDMF index for ParaView) and time series. Every file is
// written under a temporary name and renamed, so a killed run never leaves half a file.

#include "dem/dem_system.h"
#include "dem/run.h"

#include <string>
#include <vector>

namespace ratchet::io {

/// One file: /position, /velocity, /angular_velocity (N x 3), /radius, /species, /id,
/// /connectivity (N), attributes time and cycle.
void write_snapshot(const std::string& path, const dem::GrainStore& g, double time, double cycle);
/// Read grains of a snapshot (or any file with /position, /velocity, /radius) into g.
void read_snapshot(const std::string& path, const dem::SpeciesParameters& sp, dem::GrainStore& g);
double read_snapshot_time(const std::string& path);
std::size_t read_snapshot_size(const std::string& path); ///< number of grains

/// /columns (names, comma-separated attribute) and one dataset per column under /series.
void write_time_series_h5(const std::string& path, const dem::TimeSeries& series);
/// CSV with a header line.
void write_time_series_csv(const std::string& path, const dem::TimeSeries& series);

/// Temporal collection of snapshots in one XDMF file.
class XdmfIndex {
public:
  struct Entry {
    std::string file; ///< relative to the XDMF file
    double time;
    std::size_t grains;
  };
  void add(Entry e) { entries_.push_back(std::move(e)); }
  void write(const std::string& path) const;
  std::size_t size() const { return entries_.size(); }

private:
  std::vector<Entry> entries_;
};

} // namespace ratchet::io
