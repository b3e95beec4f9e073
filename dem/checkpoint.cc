// SPDX-License-Identifier: MIT
#include "dem/checkpoint.h"

#include "coupling/base/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <zlib.h>

namespace ratchet::dem {

namespace {
// Header: magic, payload length (uint64), CRC-32 of the payload (uint32); then the payload.
constexpr char kMagic[] = "RATCHET-CHECKPOINT-3";
constexpr std::size_t kMagicSize = sizeof kMagic - 1;
constexpr std::size_t kHeaderSize = kMagicSize + 8 + 4;

std::uint32_t crc32_of(const char* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) { // zlib takes uInt lengths
    const uInt chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk, n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

class Writer {
public:
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  template <class T> void put(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    out_.append(reinterpret_cast<const char*>(v.data()), sizeof(T) * v.size());
  }
  void put(const std::string& s) {
    put<std::uint64_t>(s.size());
    out_.append(s);
  }
  const std::string& bytes() const { return out_; }

private:
  std::string out_;
};

/// Reads the payload with every length checked against what is left of it.
class Reader {
public:
  Reader(const std::string& bytes, std::size_t from, std::string path)
      : in_(bytes), pos_(from), path_(std::move(path)) {}
  template <class T> void get(T& v) { read(&v, sizeof v); }
  void get(bool& v) { // any byte but 0 or 1 is not a bool
    std::uint8_t b;
    read(&b, 1);
    if (b > 1) fail("a flag byte " + std::to_string(int(b)));
    v = b == 1;
  }
  template <class T> void get(std::vector<T>& v) {
    const std::uint64_t n = count(sizeof(T));
    v.resize(n);
    read(v.data(), sizeof(T) * n);
  }
  void get(std::string& s) {
    const std::uint64_t n = count(1);
    s.resize(n);
    read(s.data(), n);
  }
  /// A count of items of `size` bytes each that must still fit in the payload.
  std::uint64_t count(std::size_t size) {
    std::uint64_t n;
    get(n);
    if (n > (in_.size() - pos_) / std::max<std::size_t>(1, size))
      fail("a length field (" + std::to_string(n) + ") exceeds the file");
    return n;
  }
  bool at_end() const { return pos_ == in_.size(); }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("checkpoint " + path_ + " is corrupt: " + what);
  }

private:
  void read(void* p, std::size_t n) {
    if (n > in_.size() - pos_) fail("it ends early");
    if (n > 0) std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& in_;
  std::size_t pos_;
  std::string path_;
};

template <class Store, class F> void for_each_vector(Store& g, F f) {
  for (auto* v : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz,
                  &g.tx, &g.ty, &g.tz})
    f(*v);
}

/// What the checksum cannot tell: a payload written by a broken run, or by another build.
void check_values(const Checkpoint& c, const Reader& r) {
  const GrainStore& g = c.grains;
  const std::size_t n = g.x.size();
  bool same_length = g.species.size() == n && g.id.size() == n;
  bool finite = std::isfinite(c.time) && std::isfinite(c.drive_start) && std::isfinite(c.dt);
  for_each_vector(g, [&](const std::vector<double>& v) {
    same_length = same_length && v.size() == n;
    finite = finite && std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  });
  if (!same_length) r.fail("the grain arrays differ in length");
  if (!finite) r.fail("a non-finite time, position, velocity or force");
  if (!(c.dt > 0)) r.fail("time step " + std::to_string(c.dt));
  for (auto s : g.species)
    if (s != small && s != big) r.fail("species byte " + std::to_string(int(s)));
  std::vector<std::uint32_t> ids = g.id;
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) r.fail("two grains share an id");
  const auto& series = c.run.series;
  if (series.rows.empty()) r.fail("no time-series rows (shaking had not started)");
  for (const auto& row : series.rows)
    if (row.size() != series.columns.size()) r.fail("a time-series row has the wrong length");
  if (c.run.snapshots_written < 0 || c.run.snapshots_written > 100000000)
    r.fail("snapshot count " + std::to_string(c.run.snapshots_written));
  if (c.wall_push.size() % 2 != 1 || !(c.wall_push[0] >= 0) || !std::isfinite(c.wall_push[0]))
    r.fail("the wall-push sums");
}
} // namespace

void write_checkpoint(const std::string& path, const DemSystem& s, const RunState& st,
                      const std::string& definition) {
  Writer w;
  w.put(definition);
  w.put(s.time), w.put(s.steps), w.put(s.drive_start), w.put(s.drive.on), w.put(s.dt());
  w.put(s.lost[0]), w.put(s.lost[1]);
  w.put(s.ledger.dissipated), w.put(s.ledger.wall_work), w.put(s.ledger.body_work);
  w.put(s.max_overlap()); // running health maximum since the last sample
  w.put(s.wall_push_state());
  w.put(s.stage_times()), w.put<std::uint64_t>(s.neighbours().builds);
  const GrainStore& g = s.grains();
  for_each_vector(g, [&](const std::vector<double>& v) { w.put(v); });
  w.put(g.species), w.put(g.id);
  w.put(st.shaking_step), w.put(st.initial_small_in_last_section), w.put(st.initial_energy);
  w.put(st.snapshots_written), w.put(st.wall_seconds);
  w.put<std::uint64_t>(st.series.columns.size());
  for (auto& c : st.series.columns) w.put(c);
  w.put<std::uint64_t>(st.series.rows.size());
  for (auto& r : st.series.rows) w.put(r);
  w.put(st.pressure_bins_sum), w.put(st.pressure_bins_count);
  const Preparation& p = st.preparation;
  w.put(p.settled), w.put(p.settle.time), w.put(p.settle.kinetic_energy_per_grain);
  w.put(p.settle.converged), w.put(p.fill.highest_top), w.put(p.fill.mean_column);
  w.put(p.seconds), w.put(p.settle_seconds);
  w.put<std::uint64_t>(st.memory.size());
  for (const auto& [name, values] : st.memory) w.put(name), w.put(values);

  const std::string& payload = w.bytes();
  std::string file(kMagic, kMagicSize);
  const std::uint64_t size = payload.size();
  const std::uint32_t crc = crc32_of(payload.data(), payload.size());
  file.append(reinterpret_cast<const char*>(&size), sizeof size);
  file.append(reinterpret_cast<const char*>(&crc), sizeof crc);
  file += payload;
  write_file_atomically(path, file);
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("checkpoint " + path + " cannot be opened");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string bytes = buf.str();
  if (bytes.size() < kHeaderSize || bytes.compare(0, kMagicSize, kMagic) != 0)
    throw std::runtime_error(path + " is not a Ratchet checkpoint (or one of an older version)");
  std::uint64_t size;
  std::uint32_t crc;
  std::memcpy(&size, bytes.data() + kMagicSize, sizeof size);
  std::memcpy(&crc, bytes.data() + kMagicSize + sizeof size, sizeof crc);
  if (size != bytes.size() - kHeaderSize)
    throw std::runtime_error("checkpoint " + path + " is truncated or extended: " +
                             std::to_string(bytes.size() - kHeaderSize) + " bytes, written " +
                             std::to_string(size));
  if (crc32_of(bytes.data() + kHeaderSize, size) != crc)
    throw std::runtime_error("checkpoint " + path +
                             " is corrupt: its checksum does not match its contents");

  Reader r(bytes, kHeaderSize, path);
  Checkpoint c;
  r.get(c.definition);
  r.get(c.time), r.get(c.steps), r.get(c.drive_start), r.get(c.drive_on), r.get(c.dt);
  r.get(c.lost[0]), r.get(c.lost[1]);
  r.get(c.ledger.dissipated), r.get(c.ledger.wall_work), r.get(c.ledger.body_work);
  r.get(c.max_overlap);
  r.get(c.wall_push);
  r.get(c.stage_seconds), r.get(c.list_builds);
  for_each_vector(c.grains, [&](std::vector<double>& v) { r.get(v); });
  r.get(c.grains.species), r.get(c.grains.id);
  RunState& st = c.run;
  r.get(st.shaking_step), r.get(st.initial_small_in_last_section), r.get(st.initial_energy);
  r.get(st.snapshots_written), r.get(st.wall_seconds);
  st.series.columns.resize(r.count(8));
  for (auto& col : st.series.columns) r.get(col);
  st.series.rows.resize(r.count(8));
  for (auto& row : st.series.rows) r.get(row);
  r.get(st.pressure_bins_sum), r.get(st.pressure_bins_count);
  Preparation& p = st.preparation;
  r.get(p.settled), r.get(p.settle.time), r.get(p.settle.kinetic_energy_per_grain);
  r.get(p.settle.converged), r.get(p.fill.highest_top), r.get(p.fill.mean_column);
  r.get(p.seconds), r.get(p.settle_seconds);
  for (std::uint64_t k = 0, n = r.count(16); k < n; ++k) {
    std::string name;
    r.get(name);
    r.get(st.memory[name]);
  }
  if (!r.at_end()) r.fail("bytes after the end of its contents");
  check_values(c, r);
  return c;
}

RunState restore_checkpoint(Checkpoint c, DemSystem& s) {
  if (c.dt != s.dt())
    throw std::runtime_error("the checkpoint was written with time step " + std::to_string(c.dt) +
                             ", this run has " + std::to_string(s.dt()));
  s.time = c.time, s.steps = c.steps, s.drive_start = c.drive_start, s.drive.on = c.drive_on;
  s.lost = c.lost;
  s.ledger = c.ledger;
  s.restore_max_overlap(c.max_overlap);
  s.restore_wall_push_state(c.wall_push);
  s.restore_bookkeeping(c.stage_seconds, c.list_builds);
  GrainStore& g = c.grains;
  // Radii and masses follow from the species and the (same) parameters.
  const SpeciesParameters& sp = s.species();
  g.radius.clear(), g.mass.clear(), g.inv_mass.clear(), g.inv_inertia.clear();
  for (auto species : g.species) {
    g.radius.push_back(0.5 * sp.diameter(species));
    g.mass.push_back(sp.mass(species));
    g.inv_mass.push_back(1.0 / sp.mass(species));
    g.inv_inertia.push_back(1.0 / sp.inertia(species));
  }
  s.grains() = std::move(g);
  return std::move(c.run);
}

} // namespace ratchet::dem
