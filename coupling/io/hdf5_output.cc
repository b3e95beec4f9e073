// SPDX-License-Identifier: MIT
#include "coupling/io/hdf5_output.h"

#include "coupling/base/atomic_file.h"
#include "dem/checkpoint.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <hdf5.h>
#include <sstream>
#include <stdexcept>

namespace ratchet::io {

namespace {

/// Owns one HDF5 identifier and closes it with the matching function.
class Handle {
public:
  Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : id_(id), close_(close) {
    if (id_ < 0) throw std::runtime_error("HDF5: cannot " + what);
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

void write_dataset(hid_t file, const std::string& name, hid_t type, const void* data,
                   std::vector<hsize_t> dims) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
               "create dataspace");
  Handle set(H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
             H5Dclose, "create dataset " + name);
  if (dims[0] > 0 && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw std::runtime_error("HDF5: cannot write dataset " + name);
}

void write_attribute(hid_t obj, const std::string& name, double v) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
  Handle a(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose, "create attribute " + name);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
}

void write_string_attribute(hid_t obj, const std::string& name, const std::string& v) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  H5Tset_size(type, v.size() + 1);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
  Handle a(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           "create attribute " + name);
  H5Awrite(a, type, v.c_str());
}

std::vector<double> read_doubles(hid_t file, const std::string& name, std::size_t& rows,
                                 std::size_t cols, const std::string& path) {
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw std::runtime_error(path + " has no dataset " + name);
  Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
  Handle space(H5Dget_space(set), H5Sclose, "get dataspace");
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank < 1 || (cols > 1 && (rank != 2 || dims[1] != cols)))
    throw std::runtime_error(path + ": dataset " + name + " has the wrong shape");
  rows = dims[0];
  std::vector<double> v(rows * cols);
  if (rows > 0 && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw std::runtime_error(path + ": cannot read " + name);
  return v;
}

/// Create path.tmp, let fill() write it, then rename over path.
template <class F> void atomic_h5(const std::string& path, F fill) {
  const std::string tmp = path + ".tmp";
  {
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                "create " + tmp);
    fill(static_cast<hid_t>(file));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename " + tmp + " to " + path);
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
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // report errors ourselves
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
              "open " + path + " as HDF5");
  std::size_t n = 0, nv = 0, nr = 0;
  const auto pos = read_doubles(file, "position", n, 3, path);
  const auto vel = read_doubles(file, "velocity", nv, 3, path);
  const auto rad = read_doubles(file, "radius", nr, 1, path);
  if (nv != n || nr != n) throw std::runtime_error(path + ": datasets differ in length");
  for (std::size_t i = 0; i < n; ++i) {
    const double d = 2 * rad[i];
    dem::Species s;
    if (std::abs(d - 1.0) < 1e-6)
      s = dem::small;
    else if (std::abs(d - sp.size_ratio) < 1e-6)
      s = dem::big;
    else
      throw std::runtime_error(path + ": grain " + std::to_string(i) + " has diameter " +
                               std::to_string(d) + ", expected 1 or grains/size ratio");
    g.add(sp, s, pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], vel[3 * i], vel[3 * i + 1],
          vel[3 * i + 2]);
  }
  if (H5Lexists(file, "angular_velocity", H5P_DEFAULT) > 0) {
    std::size_t na = 0;
    const auto ang = read_doubles(file, "angular_velocity", na, 3, path);
    for (std::size_t i = 0; i < n && na == n; ++i)
      g.wx[i] = ang[3 * i], g.wy[i] = ang[3 * i + 1], g.wz[i] = ang[3 * i + 2];
  }
}

double read_snapshot_time(const std::string& path) {
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  Handle a(H5Aopen(file, "time", H5P_DEFAULT), H5Aclose, "open attribute time");
  double t = 0;
  H5Aread(a, H5T_NATIVE_DOUBLE, &t);
  return t;
}

std::size_t read_snapshot_size(const std::string& path) {
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open " + path);
  std::size_t n = 0;
  read_doubles(file, "radius", n, 1, path);
  return n;
}

void write_time_series_h5(const std::string& path, const dem::TimeSeries& s) {
  atomic_h5(path, [&](hid_t f) {
    std::string names;
    for (const auto& c : s.columns) names += (names.empty() ? "" : ",") + c;
    write_string_attribute(f, "columns", names);
    Handle group(H5Gcreate2(f, "series", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 "create group series");
    for (std::size_t c = 0; c < s.columns.size(); ++c) {
      std::vector<double> col;
      for (const auto& r : s.rows) col.push_back(r[c]);
      write_dataset(group, s.columns[c], H5T_NATIVE_DOUBLE, col.data(), {col.size()});
    }
  });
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

void XdmfIndex::write(const std::string& path) const {
  std::ostringstream x;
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
