// SPDX-License-Identifier: MIT
#include "dem/checkpoint.h"

#include "coupling/base/atomic_file.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ratchet::dem {

namespace {
constexpr char kMagic[] = "RATCHET-CHECKPOINT-1";

class Writer {
public:
  template <class T> void put(const T& v) {
    out_.write(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T> void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out_.write(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_.write(s.data(), s.size());
  }
  std::string str() const { return out_.str(); }

private:
  std::ostringstream out_;
};

class Reader {
public:
  explicit Reader(std::string bytes) : in_(std::move(bytes)) {}
  template <class T> void get(T& v) { read(&v, sizeof v); }
  template <class T> void get(std::vector<T>& v) {
    std::uint64_t n;
    get(n);
    if (n > (1ull << 34)) throw std::runtime_error("checkpoint: corrupt length");
    v.resize(n);
    read(v.data(), sizeof(T) * n);
  }
  void get(std::string& s) {
    std::uint64_t n;
    get(n);
    if (n > (1ull << 20)) throw std::runtime_error("checkpoint: corrupt length");
    s.resize(n);
    read(s.data(), n);
  }

private:
  void read(void* p, std::size_t n) {
    if (pos_ + n > in_.size()) throw std::runtime_error("checkpoint: file is truncated");
    std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  std::string in_;
  std::size_t pos_ = 0;
};
} // namespace

void write_checkpoint(const std::string& path, const DemSystem& s, const RunState& st) {
  Writer w;
  w.put(std::string(kMagic));
  w.put(s.time), w.put(s.steps), w.put(s.drive_start), w.put(s.drive.on), w.put(s.dt());
  w.put(s.lost[0]), w.put(s.lost[1]);
  w.put(s.ledger.dissipated), w.put(s.ledger.wall_work), w.put(s.ledger.body_work);
  w.put(s.max_overlap()); // running health maximum since the last sample
  w.put(s.wall_push_state());
  const GrainStore& g = s.grains();
  for (auto* v : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz,
                  &g.tx, &g.ty, &g.tz})
    w.put(*v);
  w.put(g.species), w.put(g.id);
  w.put(st.shaking_step), w.put(st.initial_small_in_last_section), w.put(st.initial_energy);
  w.put(st.snapshots_written), w.put(st.wall_seconds);
  w.put<std::uint64_t>(st.series.columns.size());
  for (auto& c : st.series.columns) w.put(c);
  w.put<std::uint64_t>(st.series.rows.size());
  for (auto& r : st.series.rows) w.put(r);
  w.put(st.pressure_bins_sum), w.put(st.pressure_bins_count);
  write_file_atomically(path, w.str());
}

RunState read_checkpoint(const std::string& path, DemSystem& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint " + path + " cannot be opened");
  std::stringstream buf;
  buf << in.rdbuf();
  Reader r(buf.str());
  std::string magic;
  r.get(magic);
  if (magic != kMagic) throw std::runtime_error(path + " is not a Ratchet checkpoint");
  double dt;
  r.get(s.time), r.get(s.steps), r.get(s.drive_start), r.get(s.drive.on), r.get(dt);
  if (dt != s.dt())
    throw std::runtime_error("checkpoint " + path + " was written with another time step");
  r.get(s.lost[0]), r.get(s.lost[1]);
  r.get(s.ledger.dissipated), r.get(s.ledger.wall_work), r.get(s.ledger.body_work);
  double max_overlap;
  r.get(max_overlap);
  s.restore_max_overlap(max_overlap);
  std::vector<double> push;
  r.get(push);
  s.restore_wall_push_state(push);
  GrainStore g;
  for (auto* v : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz,
                  &g.tx, &g.ty, &g.tz})
    r.get(*v);
  r.get(g.species), r.get(g.id);
  // Radii and masses follow from the species and the (same) parameters.
  const SpeciesParameters& sp = s.species();
  for (auto sps : g.species) {
    g.radius.push_back(0.5 * sp.diameter(sps));
    g.mass.push_back(sp.mass(sps));
    g.inv_mass.push_back(1.0 / sp.mass(sps));
    g.inv_inertia.push_back(1.0 / sp.inertia(sps));
  }
  s.grains() = std::move(g);
  RunState st;
  r.get(st.shaking_step), r.get(st.initial_small_in_last_section), r.get(st.initial_energy);
  r.get(st.snapshots_written), r.get(st.wall_seconds);
  std::uint64_t nc, nr;
  r.get(nc);
  st.series.columns.resize(nc);
  for (auto& c : st.series.columns) r.get(c);
  r.get(nr);
  st.series.rows.resize(nr);
  for (auto& row : st.series.rows) r.get(row);
  r.get(st.pressure_bins_sum), r.get(st.pressure_bins_count);
  return st;
}

} // namespace ratchet::dem
