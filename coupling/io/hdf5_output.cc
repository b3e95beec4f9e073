// SPDX-License-Identifier: MIT
#include "coupling/io/hdf5_output.h"

#include "coupling/base/atomic_file.h"
#include "dem/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <hdf5.h>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ratchet::io {

namespace {

/// Owns one HDF5 identifier and closes it with the matching function; throws `error` if the
/// call that made it failed.
class Handle {
public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& error) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error(error);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }

private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

/// Keeps the HDF5 library from printing its error stack while a file is read: every failure
/// becomes an exception that names the file. The previous handler comes back afterwards.
class QuietHdf5Errors {
public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &handler_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, handler_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

private:
  H5E_auto2_t handler_ = nullptr;
  void* data_ = nullptr;
};

void write_dataset(hid_t file, const std::string& name, hid_t type, const void* data,
                   std::vector<hsize_t> dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "HDF5: cannot create dataspace");
  Handle set(H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "HDF5: cannot create dataset " + name);
  if (dims[0] > 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error("HDF5: cannot write dataset " + name);
}

void write_attribute(hid_t obj, const std::string& name, double v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "HDF5: cannot create dataspace");
  Handle a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose, "HDF5: cannot create attribute " + name);
  if (H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0)
    throw std::runtime_error("HDF5: cannot write attribute " + name);
}

void write_string_attribute(hid_t obj, const std::string& name, const std::string& v) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "HDF5: cannot copy string type");
  H5Tset_size(type, v.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "HDF5: cannot create dataspace");
  Handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           "HDF5: cannot create attribute " + name);
  if (H5Awrite(a, type, v.c_str()) < 0)
    throw std::runtime_error("HDF5: cannot write attribute " + name);
}

// ----- Reading: every message names the file and says what is wrong with it ---------------

/// Snapshots store grain ids and connectivity as 32-bit ints: no snapshot holds more grains.
/// The bound also keeps rows x columns x bytes far from overflowing.
constexpr hsize_t kMaxGrains = std::numeric_limits<std::int32_t>::max();

std::string type_class_name(H5T_class_t c) {
  switch (c) {
  case H5T_INTEGER:
    return "integers";
  case H5T_FLOAT:
    return "floating-point numbers";
  case H5T_STRING:
    return "strings";
  case H5T_COMPOUND:
    return "compound records";
  case H5T_ARRAY:
    return "arrays";
  case H5T_ENUM:
    return "enumerations";
  case H5T_VLEN:
    return "variable-length sequences";
  default:
    return "non-numeric values";
  }
}

Handle open_for_reading(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw std::runtime_error(path + ": not an HDF5 file");
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                path + ": cannot open the HDF5 file (damaged or locked?)");
}

/// Rows of a numeric dataset of shape (N) (cols = 1; N x 1 is accepted too) or N x cols,
/// checked before anything is allocated: a damaged or foreign file may declare any extent,
/// including a negative count written as unsigned (close to 2^64).
std::size_t dataset_rows(hid_t file, const std::string& name, std::size_t cols,
                         const std::string& path) {
  const std::string where = path + ": dataset /" + name;
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw std::runtime_error(path + " has no dataset /" + name);
  Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose,
             where + " cannot be opened (not a dataset?)");
  Handle type(H5Dget_type(set), H5Tclose, where + ": cannot read its type");
  const H5T_class_t type_class = H5Tget_class(type);
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER)
    throw std::runtime_error(where + " holds " + type_class_name(type_class) +
                             ", expected numbers");
  Handle space(H5Dget_space(set), H5Sclose, where + ": cannot read its shape");
  const std::string expected = cols == 1 ? "(N)" : "(N x " + std::to_string(cols) + "), N grains";
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 1 || rank > 2)
    throw std::runtime_error(where + " has " + std::to_string(rank) +
                             " dimensions, expected shape " + expected);
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  if ((rank == 1 && cols != 1) || dims[1] != cols)
    throw std::runtime_error(where + " has shape (" + std::to_string(dims[0]) +
                             (rank == 2 ? " x " + std::to_string(dims[1]) : "") + "), expected " +
                             expected);
  if (dims[0] > kMaxGrains)
    throw std::runtime_error(where + " declares " + std::to_string(dims[0]) +
                             " rows, more than the " + std::to_string(kMaxGrains) +
                             " grains a snapshot can hold (damaged file?)");
  // Uncompressed values take their full size on disk: a larger declared extent means a
  // damaged file, found here rather than by an allocation of that size.
  Handle plist(H5Dget_create_plist(set), H5Pclose, where + ": cannot read its properties");
  hsize_t file_bytes = 0;
  const hsize_t declared_bytes = dims[0] * cols * H5Tget_size(type);
  if (H5Pget_nfilters(plist) == 0 && H5Fget_filesize(file, &file_bytes) >= 0 &&
      declared_bytes > file_bytes)
    throw std::runtime_error(where + " declares " + std::to_string(dims[0]) + " rows (" +
                             std::to_string(declared_bytes) + " bytes), more than the file's " +
                             std::to_string(file_bytes) + " bytes (damaged file?)");
  return static_cast<std::size_t>(dims[0]);
}

/// A dataset checked by dataset_rows, converted to doubles (row-major).
std::vector<double> read_doubles(hid_t file, const std::string& name, std::size_t cols,
                                 const std::string& path, std::size_t& rows) {
  rows = dataset_rows(file, name, cols, path);
  const std::string where = path + ": dataset /" + name;
  std::vector<double> v;
  try {
    v.resize(rows * cols);
  } catch (const std::bad_alloc&) {
    throw std::runtime_error(where + ": not enough memory for its " + std::to_string(rows) +
                             " rows");
  }
  Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, where + " cannot be opened");
  if (rows > 0 && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error(where + ": cannot read its values (damaged file?)");
  return v;
}

double read_time_attribute(hid_t file, const std::string& path) {
  if (H5Aexists(file, "time") <= 0)
    throw std::runtime_error(path + " has no attribute time (not a Ratchet snapshot?)");
  Handle a(H5Aopen(file, "time", H5P_DEFAULT), H5Aclose, path + ": cannot open attribute time");
  Handle type(H5Aget_type(a), H5Tclose, path + ": cannot read the type of attribute time");
  const H5T_class_t type_class = H5Tget_class(type);
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER)
    throw std::runtime_error(path + ": attribute time holds " + type_class_name(type_class) +
                             ", expected a number");
  Handle space(H5Aget_space(a), H5Sclose, path + ": cannot read the shape of attribute time");
  const hssize_t values = H5Sget_simple_extent_npoints(space);
  if (values != 1)
    throw std::runtime_error(path + ": attribute time holds " + std::to_string(values) +
                             " values, expected one");
  double t = 0;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &t) < 0)
    throw std::runtime_error(path + ": cannot read attribute time");
  if (!std::isfinite(t)) throw std::runtime_error(path + ": attribute time is not finite");
  return t;
}

/// Create path.tmp, let fill() write it, then rename over path.
template <class F> void atomic_h5(const std::string& path, F fill) {
  const std::string tmp = path + ".tmp";
  QuietHdf5Errors quiet; // a failed write is reported once, by our exception
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("HDF5: cannot create " + tmp);
  }
  try {
    fill(file);
  } catch (...) {
    H5Fclose(file);
    std::remove(tmp.c_str()); // the previous version of `path` stays as it was
    throw;
  }
  // H5Fclose writes the metadata and buffered data: a full disk may show only here.
  if (H5Fclose(file) < 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("HDF5: cannot write " + path +
                             " (closing the file failed: disk "
                             "full or file too large?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
  }
}

} // namespace

void write_snapshot(const std::string& path, const dem::GrainStore& g, double time, double cycle) {
  // Output in stable grain order (by id), independent of the memory sort.
  const std::size_t n = g.size();
  std::vector<std::size_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[i] = i;
  std::sort(by_id.begin(), by_id.end(), [&](auto a, auto b) { return g.id[a] < g.id[b]; });
  std::vector<double> pos(3 * n), vel(3 * n), ang(3 * n), rad(n);
  std::vector<int> species(n), id(n), conn(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = by_id[k];
    pos[3 * k] = g.x[i], pos[3 * k + 1] = g.y[i], pos[3 * k + 2] = g.z[i];
    vel[3 * k] = g.vx[i], vel[3 * k + 1] = g.vy[i], vel[3 * k + 2] = g.vz[i];
    ang[3 * k] = g.wx[i], ang[3 * k + 1] = g.wy[i], ang[3 * k + 2] = g.wz[i];
    rad[k] = g.radius[i], species[k] = g.species[i], id[k] = static_cast<int>(g.id[i]);
    conn[k] = static_cast<int>(k);
  }
  atomic_h5(path, [&](hid_t f) {
    write_dataset(f, "position", H5T_NATIVE_DOUBLE, pos.data(), {n, 3});
    write_dataset(f, "velocity", H5T_NATIVE_DOUBLE, vel.data(), {n, 3});
    write_dataset(f, "angular_velocity", H5T_NATIVE_DOUBLE, ang.data(), {n, 3});
    write_dataset(f, "radius", H5T_NATIVE_DOUBLE, rad.data(), {n});
    write_dataset(f, "species", H5T_NATIVE_INT, species.data(), {n});
    write_dataset(f, "id", H5T_NATIVE_INT, id.data(), {n});
    write_dataset(f, "connectivity", H5T_NATIVE_INT, conn.data(), {n});
    write_attribute(f, "time", time);
    write_attribute(f, "cycle", cycle);
  });
}

void read_snapshot(const std::string& path, const dem::SpeciesParameters& sp, dem::GrainStore& g) {
  QuietHdf5Errors quiet;
  Handle file = open_for_reading(path);
  std::size_t n = 0, nv = 0, nr = 0, na = 0;
  const auto pos = read_doubles(file, "position", 3, path, n);
  const auto vel = read_doubles(file, "velocity", 3, path, nv);
  const auto rad = read_doubles(file, "radius", 1, path, nr);
  const bool spin = H5Lexists(file, "angular_velocity", H5P_DEFAULT) > 0;
  std::vector<double> ang;
  if (spin) ang = read_doubles(file, "angular_velocity", 3, path, na);
  if (nv != n || nr != n || (spin && na != n))
    throw std::runtime_error(path + ": datasets differ in length (position " + std::to_string(n) +
                             ", velocity " + std::to_string(nv) + ", radius " + std::to_string(nr) +
                             (spin ? ", angular_velocity " + std::to_string(na) : "") + ")");
  // Check every grain before adding any: a rejected file leaves g as it was.
  std::vector<dem::Species> species(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = 2 * rad[i];
    if (std::abs(d - 1.0) < 1e-6)
      species[i] = dem::small;
    else if (std::abs(d - sp.size_ratio) < 1e-6)
      species[i] = dem::big;
    else
      throw std::runtime_error(path + ": grain " + std::to_string(i) + " has diameter " +
                               std::to_string(d) + ", expected 1 or grains/size ratio");
    for (std::size_t k = 3 * i; k < 3 * i + 3; ++k)
      if (!std::isfinite(pos[k]) || !std::isfinite(vel[k]) || (spin && !std::isfinite(ang[k])))
        throw std::runtime_error(path + ": grain " + std::to_string(i) +
                                 " has a non-finite position or velocity");
  }
  const std::size_t first = g.size();
  for (std::size_t i = 0; i < n; ++i)
    g.add(sp, species[i], pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], vel[3 * i], vel[3 * i + 1],
          vel[3 * i + 2]);
  if (!spin) return;
  for (std::size_t i = 0; i < n; ++i) {
    g.wx[first + i] = ang[3 * i];
    g.wy[first + i] = ang[3 * i + 1];
    g.wz[first + i] = ang[3 * i + 2];
  }
}

double read_snapshot_time(const std::string& path) {
  QuietHdf5Errors quiet;
  Handle file = open_for_reading(path);
  return read_time_attribute(file, path);
}

std::size_t read_snapshot_size(const std::string& path) {
  QuietHdf5Errors quiet;
  Handle file = open_for_reading(path);
  return dataset_rows(file, "radius", 1, path);
}

namespace {
/// Column names as attribute `columns` of the file, one dataset per column under /group.
void write_columns(hid_t f, const std::string& group_name, const dem::TimeSeries& s) {
  std::string names;
  for (const auto& c : s.columns) names += (names.empty() ? "" : ",") + c;
  write_string_attribute(f, "columns", names);
  Handle group(H5Gcreate2(f, group_name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
               "HDF5: cannot create group " + group_name);
  for (std::size_t c = 0; c < s.columns.size(); ++c) {
    std::vector<double> col;
    for (const auto& r : s.rows) col.push_back(r[c]);
    write_dataset(group, s.columns[c], H5T_NATIVE_DOUBLE, col.data(), {col.size()});
  }
}
} // namespace

void write_time_series_h5(const std::string& path, const dem::TimeSeries& s) {
  atomic_h5(path, [&](hid_t f) { write_columns(f, "series", s); });
}

void write_table_h5(const std::string& path,
                    const std::vector<std::pair<std::string, std::string>>& attributes,
                    const dem::TimeSeries& table) {
  atomic_h5(path, [&](hid_t f) {
    for (const auto& [name, value] : attributes) write_string_attribute(f, name, value);
    write_columns(f, "table", table);
  });
}

dem::TimeSeries read_time_series_h5(const std::string& path,
                                    const std::vector<std::string>& columns) {
  Handle f = open_for_reading(path);
  dem::TimeSeries s;
  s.columns = columns;
  std::vector<std::vector<double>> data;
  for (const auto& c : columns) {
    std::size_t rows = 0;
    data.push_back(read_doubles(f, "series/" + c, 1, path, rows));
    if (rows != data.front().size())
      throw std::runtime_error(path + ": column " + c + " has " + std::to_string(rows) +
                               " rows, column " + columns.front() + " " +
                               std::to_string(data.front().size()));
  }
  const std::size_t rows = data.empty() ? 0 : data.front().size();
  s.rows.assign(rows, std::vector<double>(columns.size()));
  for (std::size_t c = 0; c < columns.size(); ++c)
    for (std::size_t r = 0; r < rows; ++r) s.rows[r][c] = data[c][r];
  return s;
}

void write_time_series_csv(const std::string& path, const dem::TimeSeries& s) {
  std::ostringstream out;
  for (std::size_t c = 0; c < s.columns.size(); ++c) out << (c ? "," : "") << s.columns[c];
  out << "\n";
  out.precision(10);
  for (const auto& r : s.rows) {
    for (std::size_t c = 0; c < r.size(); ++c) out << (c ? "," : "") << r[c];
    out << "\n";
  }
  write_file_atomically(path, out.str());
}

void XdmfIndex::add(Entry e) {
  if (!std::isfinite(e.time))
    throw std::invalid_argument("XDMF index: snapshot " + e.file + " has a non-finite time");
  // Sorted by time, one grid per time: a viewer merges grids at one time into one frame.
  auto at = std::lower_bound(entries_.begin(), entries_.end(), e.time,
                             [](const Entry& a, double t) { return a.time < t; });
  if (at != entries_.end() && at->time == e.time)
    *at = std::move(e);
  else
    entries_.insert(at, std::move(e));
}

void XdmfIndex::write(const std::string& path) const {
  std::ostringstream x;
  // Every digit of the time: two snapshots a few steps apart differ only after the sixth.
  x.precision(std::numeric_limits<double>::max_digits10);
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"2.0\">\n<Domain>\n"
       "<Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries_) {
    const std::size_t n = e.grains;
    auto item = [&](const std::string& ds, const std::string& dims, const char* type) {
      std::ostringstream s;
      s << "<DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\""
        << (std::string(type) == "Int" ? 4 : 8) << "\" Format=\"HDF\">" << e.file << ":/" << ds
        << "</DataItem>";
      return s.str();
    };
    const std::string n1 = std::to_string(n), n3 = n1 + " 3";
    x << " <Grid Name=\"step\" GridType=\"Uniform\">\n  <Time Value=\"" << e.time << "\"/>\n"
      << "  <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\">" << item("connectivity", n1, "Int") << "</Topology>\n"
      << "  <Geometry GeometryType=\"XYZ\">" << item("position", n3, "Float") << "</Geometry>\n"
      << "  <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">"
      << item("velocity", n3, "Float") << "</Attribute>\n"
      << "  <Attribute Name=\"angular_velocity\" AttributeType=\"Vector\" Center=\"Node\">"
      << item("angular_velocity", n3, "Float") << "</Attribute>\n"
      << "  <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">"
      << item("radius", n1, "Float") << "</Attribute>\n"
      << "  <Attribute Name=\"species\" AttributeType=\"Scalar\" Center=\"Node\">"
      << item("species", n1, "Int") << "</Attribute>\n </Grid>\n";
  }
  x << "</Grid>\n</Domain>\n</Xdmf>\n";
  write_file_atomically(path, x.str());
}

} // namespace ratchet::io
