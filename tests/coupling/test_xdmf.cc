// SPDX-License-Identifier: MIT
// particles.xdmf is what a viewer opens: every step must parse as XML, carry a time that is
// strictly larger than the previous one and equal to its snapshot's `time` attribute, and point
// at datasets that exist with exactly the dimensions and number type the XML states. ParaView
// 5.11 merges two grids at one time into one multiblock frame and shows it empty; a DEM run's
// last periodic snapshot and its final one are a few steps apart, so their times must be
// written with every digit. cases/check_paraview.py checks the same files in ParaView itself.
#include "coupling/io/hdf5_output.h"
#include "coupling/jobs/dem_job.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ratchet {
namespace {

namespace fs = std::filesystem;

// ----- A small XML parser: enough for XDMF, strict about well-formedness ---------------------

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<Element> children;

  std::vector<const Element*> all(const std::string& child) const {
    std::vector<const Element*> found;
    for (const auto& c : children)
      if (c.name == child) found.push_back(&c);
    return found;
  }
  const Element& one(const std::string& child) const {
    const auto found = all(child);
    if (found.size() != 1)
      throw std::runtime_error("<" + name + "> has " + std::to_string(found.size()) + " <" + child +
                               ">, expected one");
    return *found[0];
  }
  const std::string& attribute(const std::string& key) const {
    const auto it = attributes.find(key);
    if (it == attributes.end()) throw std::runtime_error("<" + name + "> has no " + key);
    return it->second;
  }
};

/// Parses a declaration, nested elements with quoted attributes, text and comments; throws on
/// an unclosed or mismatched tag, a duplicate attribute or content after the root.
class XmlParser {
public:
  explicit XmlParser(std::string text) : s_(std::move(text)) {}
  Element parse() {
    skip_space();
    if (starts("<?")) pos_ = after("?>");
    skip_space();
    Element root = element();
    skip_space();
    if (pos_ != s_.size()) fail("content after the root element");
    return root;
  }

private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML at character " + std::to_string(pos_) + ": " + what);
  }
  bool starts(const char* t) const { return s_.compare(pos_, std::strlen(t), t) == 0; }
  std::size_t after(const char* t) const {
    const std::size_t at = s_.find(t, pos_);
    if (at == std::string::npos) fail(std::string("no closing ") + t);
    return at + std::strlen(t);
  }
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  void expect(char c) {
    if (pos_ >= s_.size() || s_[pos_] != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == ':' || s_[pos_] == '-'))
      ++pos_;
    if (pos_ == start) fail("expected a name");
    return s_.substr(start, pos_ - start);
  }
  Element element() {
    expect('<');
    Element e;
    e.name = name();
    for (;;) {
      skip_space();
      if (starts("/>")) {
        pos_ += 2;
        return e;
      }
      if (starts(">")) {
        ++pos_;
        break;
      }
      const std::string key = name();
      skip_space();
      expect('=');
      skip_space();
      if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("unquoted value");
      const char quote = s_[pos_++];
      const std::size_t end = s_.find(quote, pos_);
      if (end == std::string::npos) fail("unterminated value of " + key);
      if (!e.attributes.emplace(key, s_.substr(pos_, end - pos_)).second)
        fail("duplicate attribute " + key);
      pos_ = end + 1;
    }
    for (;;) {
      if (pos_ >= s_.size()) fail("unclosed <" + e.name + ">");
      if (starts("</")) {
        pos_ += 2;
        if (name() != e.name) fail("mismatched closing tag of <" + e.name + ">");
        skip_space();
        expect('>');
        return e;
      }
      if (starts("<!--")) {
        pos_ = after("-->");
      } else if (starts("<")) {
        e.children.push_back(element());
      } else {
        const std::size_t end = s_.find('<', pos_);
        if (end == std::string::npos) fail("unclosed <" + e.name + ">");
        e.text += s_.substr(pos_, end - pos_);
        pos_ = end;
      }
    }
  }

  std::string s_;
  std::size_t pos_ = 0;
};

// ----- The checks of one XDMF file against the HDF5 files it points to -----------------------

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

/// The whole string as a double (no trailing characters), or an exception.
double parse_double(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    throw std::runtime_error("\"" + s + "\" is not a finite number");
  return v;
}

std::vector<hsize_t> parse_dimensions(const std::string& s) {
  std::vector<hsize_t> dims;
  std::istringstream in(s);
  for (unsigned long long d; in >> d;) dims.push_back(d);
  if (!in.eof() || dims.empty()) throw std::runtime_error("bad Dimensions \"" + s + "\"");
  return dims;
}

/// A DataItem "file:/dataset": the file exists (relative to the XDMF file), holds the dataset
/// with exactly the stated dimensions, number class and precision. Returns the file.
fs::path check_data_item(const Element& item, const fs::path& dir) {
  EXPECT_EQ(item.attribute("Format"), "HDF");
  const std::string ref = trimmed(item.text);
  const std::size_t colon = ref.rfind(":/");
  if (colon == std::string::npos) throw std::runtime_error("DataItem \"" + ref + "\"");
  const fs::path file = dir / ref.substr(0, colon);
  const std::string dataset = ref.substr(colon + 1);
  if (!fs::exists(file)) throw std::runtime_error(file.string() + " does not exist");
  const std::vector<hsize_t> stated = parse_dimensions(item.attribute("Dimensions"));
  const std::string number = item.attribute("NumberType");
  const std::size_t precision = std::stoul(item.attribute("Precision"));

  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error("cannot open " + file.string());
  const hid_t set = H5Lexists(f, dataset.c_str(), H5P_DEFAULT) > 0
                        ? H5Dopen2(f, dataset.c_str(), H5P_DEFAULT)
                        : -1;
  EXPECT_GE(set, 0) << ref << ": no such dataset";
  if (set >= 0) {
    const hid_t space = H5Dget_space(set), type = H5Dget_type(set);
    std::vector<hsize_t> dims(std::max(0, H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    EXPECT_EQ(dims, stated) << ref << ": dimensions";
    const H5T_class_t type_class = H5Tget_class(type);
    EXPECT_EQ(type_class, number == "Float" ? H5T_FLOAT
                          : number == "Int" ? H5T_INTEGER
                                            : H5T_NO_CLASS)
        << ref << ": NumberType " << number;
    EXPECT_EQ(H5Tget_size(type), precision) << ref << ": Precision";
    H5Tclose(type), H5Sclose(space), H5Dclose(set);
  }
  H5Fclose(f);
  return file;
}

struct XdmfStep {
  double time;
  fs::path file;
  std::size_t grains;
};

/// Every check of the header on one XDMF file; the steps it lists, in order.
std::vector<XdmfStep> check_xdmf(const fs::path& xdmf) {
  const Element root = XmlParser(read(xdmf)).parse();
  EXPECT_EQ(root.name, "Xdmf");
  const Element& collection = root.one("Domain").one("Grid");
  EXPECT_EQ(collection.attribute("GridType"), "Collection");
  EXPECT_EQ(collection.attribute("CollectionType"), "Temporal");
  std::vector<XdmfStep> steps;
  for (const Element* grid : collection.all("Grid")) {
    SCOPED_TRACE("step " + std::to_string(steps.size()));
    EXPECT_EQ(grid->attribute("GridType"), "Uniform");
    const double time = parse_double(grid->one("Time").attribute("Value"));
    if (!steps.empty()) {
      EXPECT_GT(time, steps.back().time) << "times not strictly increasing";
    }
    const Element& topology = grid->one("Topology");
    EXPECT_EQ(topology.attribute("TopologyType"), "Polyvertex");
    EXPECT_EQ(topology.attribute("NodesPerElement"), "1");
    const std::size_t grains = std::stoul(topology.attribute("NumberOfElements"));
    std::vector<const Element*> items{&topology.one("DataItem"),
                                      &grid->one("Geometry").one("DataItem")};
    for (const Element* a : grid->all("Attribute")) items.push_back(&a->one("DataItem"));
    std::set<fs::path> files;
    for (const Element* item : items) {
      files.insert(check_data_item(*item, xdmf.parent_path()));
      EXPECT_EQ(parse_dimensions(item->attribute("Dimensions"))[0], grains)
          << "a DataItem of another length than NumberOfElements";
    }
    EXPECT_EQ(files.size(), 1u) << "one step, one snapshot file";
    const fs::path file = *files.begin();
    EXPECT_EQ(io::read_snapshot_size(file.string()), grains) << file;
    // Exactly: the XML has every digit of the double.
    const double attribute = io::read_snapshot_time(file.string());
    EXPECT_EQ(attribute, time) << std::setprecision(17) << file << ": time attribute " << attribute
                               << ", XDMF Time " << time;
    steps.push_back({time, file, grains});
  }
  return steps;
}

// ----- Tests --------------------------------------------------------------------------------

TEST(Xdmf, ADemRunsStepsMatchTheirSnapshotsAlsoAfterResume) {
  // Snapshots every 0.005 cycles of a 0.0201-cycle run: the start, 4 periodic, and the final
  // one a few steps after the last periodic one, as in the README's main job. A checkpoint at
  // 0.01 and 0.02 cycles: --resume continues from 0.02, rebuilds the index from the snapshots
  // on disk (their time attributes) and writes the final snapshot again at the same time; the
  // index must come out the same, one grid per time.
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_xdmf";
  fs::remove_all(dir);
  auto run = [&](bool resume) {
    DemJob job;
    JobOptions o;
    if (!resume)
      o.overrides = {"channel/sections=1",
                     "grains/small count=60",
                     "grains/big count=20",
                     "initial state/settle max time=2",
                     "run/cycles=0.0201",
                     "run/snapshot interval=0.005",
                     "run/checkpoint interval=0.01",
                     "diagnostics/samples per cycle=100",
                     "integration/threads=1"};
    o.output_dir = dir.string();
    o.quiet = true;
    o.resume = resume;
    ::testing::internal::CaptureStdout();
    const int code = run_job(job, o);
    ::testing::internal::GetCapturedStdout();
    return code;
  };
  ASSERT_EQ(run(false), 0);
  const std::string first = read(dir / "particles.xdmf");
  const auto steps = check_xdmf(dir / "particles.xdmf");
  ASSERT_EQ(steps.size(), 6u);
  std::set<fs::path> files;
  for (const auto& s : steps) {
    EXPECT_EQ(s.grains, 80u);
    files.insert(s.file);
  }
  EXPECT_EQ(files.size(), steps.size()) << "two steps show one snapshot";

  ASSERT_EQ(run(true), 0);
  EXPECT_EQ(read(dir / "particles.xdmf"), first) << "the resumed run's index differs";
  EXPECT_EQ(check_xdmf(dir / "particles.xdmf").size(), 6u);
}

TEST(Xdmf, TimesEqualInSixDigitsStayTwoSteps) {
  // The README main job's last two snapshots: t = 92.92941 and 92.92943 print alike with six
  // significant digits (92.9294). With every digit they are two steps, each equal to its file.
  const fs::path dir = fs::path(::testing::TempDir()) / "ratchet_xdmf_digits";
  fs::remove_all(dir);
  fs::create_directories(dir / "particles");
  dem::SpeciesParameters sp;
  dem::GrainStore g;
  g.add(sp, dem::small, 0, 1, 0.5);
  g.add(sp, dem::big, 0, 3, 0.7);
  io::XdmfIndex index;
  const double times[] = {0.0, 92.92941, 92.92943};
  for (int k = 0; k < 3; ++k) {
    const std::string name = "particles/particles_0000" + std::to_string(k) + ".h5";
    io::write_snapshot((dir / name).string(), g, times[k], k);
    index.add({name, times[k], g.size()});
  }
  index.write((dir / "particles.xdmf").string());
  const auto steps = check_xdmf(dir / "particles.xdmf");
  ASSERT_EQ(steps.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(steps[k].time, times[k]);
}

TEST(Xdmf, TheIndexHoldsOneGridPerTimeInTimeOrder) {
  // An entry at the time of an existing one replaces it (a snapshot written again after a
  // resume); entries are kept in time order whatever the order of adding.
  io::XdmfIndex index;
  index.add({"a.h5", 1.0, 10});
  index.add({"c.h5", 3.0, 10});
  index.add({"b.h5", 2.0, 10});
  index.add({"b2.h5", 2.0, 12});
  ASSERT_EQ(index.size(), 3u);
  const auto& e = index.entries();
  EXPECT_EQ(e[0].file, "a.h5");
  EXPECT_EQ(e[1].file, "b2.h5");
  EXPECT_EQ(e[1].grains, 12u);
  EXPECT_EQ(e[2].file, "c.h5");
  // Times one ulp apart are two times.
  index.add({"d.h5", std::nextafter(3.0, 4.0), 10});
  EXPECT_EQ(index.size(), 4u);
  EXPECT_THROW(index.add({"nan.h5", std::nan(""), 10}), std::invalid_argument);
  EXPECT_EQ(index.size(), 4u);
}

TEST(Xdmf, TheParserRejectsMalformedXml) {
  // The checks above are only as good as the parser: it must refuse what a viewer refuses.
  EXPECT_NO_THROW(XmlParser("<?xml version=\"1.0\" ?><a x=\"1\"><b/>t<c></c></a>").parse());
  for (const char* bad :
       {"<a><b></a>", "<a>", "<a x=1></a>", "<a x=\"1\" x=\"2\"/>", "<a/><b/>", "<a x=\"1></a>"})
    EXPECT_THROW(XmlParser(bad).parse(), std::runtime_error) << bad;
}

} // namespace
} // namespace ratchet
