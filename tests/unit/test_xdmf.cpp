// XDMF files over the snapshots (core/src/io/xdmf.cpp): the XML's elements, counts, dimensions and
// number types for a two-type snapshot, the series' order, and the errors. That ParaView reads them
// is CTest paraview.series (tests/paraview/check_series.py).
#include <hdf5.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cloudfall/errors.hpp"
#include "cloudfall/testing.hpp"
#include "cloudfall_core/snapshot.hpp"
#include "cloudfall_core/xdmf.hpp"
#include "sink_fields.hpp"

using Catch::Matchers::Contains;
using cloudfall::Error;
using cloudfall::Particles;
using cloudfall::ParticleSet;
using cloudfall::ParticleType;
using cloudfall::core::SnapshotMeta;
namespace core = cloudfall::core;
namespace fs = std::filesystem;

namespace {

// An element of the parsed XML: name, attributes, text and children.
struct Element {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::string text;
  std::vector<Element> children;

  std::vector<const Element*> all(const std::string& child) const {
    std::vector<const Element*> out;
    for (const auto& c : children)
      if (c.name == child) out.push_back(&c);
    return out;
  }
  const Element& one(const std::string& child) const {
    const auto found = all(child);
    REQUIRE(found.size() == 1);
    return *found.front();
  }
  std::string at(const std::string& key) const {
    const auto it = attrs.find(key);
    return it == attrs.end() ? "(no " + key + ")" : it->second;
  }
};

// Enough of XML for what xdmf.cpp writes: the declaration, comments, elements with quoted
// attributes, text, and the five entities. Fails the test on anything malformed (a tag closed by
// another name, text after the root, an unknown entity).
class XmlParser {
 public:
  explicit XmlParser(std::string s) : s_(std::move(s)) {}

  Element document() {
    skip_misc();
    Element root = element();
    skip_misc();
    REQUIRE(pos_ == s_.size());
    return root;
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool starts(const char* t) const { return s_.compare(pos_, std::strlen(t), t) == 0; }
  void skip_past(const char* t) {
    const auto end = s_.find(t, pos_);
    REQUIRE(end != std::string::npos);
    pos_ = end + std::strlen(t);
  }
  void skip_misc() {
    for (skip_space(); starts("<?") || starts("<!--"); skip_space()) skip_past(starts("<?") ? "?>" : "-->");
  }
  std::string name() {
    const std::size_t b = pos_;
    while (pos_ < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == ':' || s_[pos_] == '_'))
      ++pos_;
    REQUIRE(pos_ > b);
    return s_.substr(b, pos_ - b);
  }
  std::string unescape(const std::string& t) const {
    static const std::map<std::string, char> entities = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    std::string out;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] != '&') {
        out += t[i];
        continue;
      }
      const auto semi = t.find(';', i);
      REQUIRE(semi != std::string::npos);
      const auto e = entities.find(t.substr(i + 1, semi - i - 1));
      REQUIRE(e != entities.end());
      out += e->second;
      i = semi;
    }
    return out;
  }
  Element element() {
    REQUIRE(s_[pos_] == '<');
    ++pos_;
    Element e;
    e.name = name();
    for (skip_space(); s_[pos_] != '>' && s_[pos_] != '/'; skip_space()) {
      const std::string key = name();
      REQUIRE(s_.compare(pos_, 2, "=\"") == 0);
      pos_ += 2;
      const auto end = s_.find('"', pos_);
      REQUIRE(end != std::string::npos);
      REQUIRE(e.attrs.emplace(key, unescape(s_.substr(pos_, end - pos_))).second);
      pos_ = end + 1;
    }
    if (starts("/>")) {
      pos_ += 2;
      return e;
    }
    ++pos_;
    for (;;) {
      const auto lt = s_.find('<', pos_);
      REQUIRE(lt != std::string::npos);
      e.text += unescape(s_.substr(pos_, lt - pos_));
      pos_ = lt;
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("</")) {
        pos_ += 2;
        REQUIRE(name() == e.name);
        REQUIRE(s_[pos_] == '>');
        ++pos_;
        return e;
      } else {
        e.children.push_back(element());
      }
    }
  }

  std::string s_;
  std::size_t pos_ = 0;
};

Element parse_file(const fs::path& p) {
  std::ifstream in(p);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return XmlParser(ss.str()).document();
}

// A folder under the build tree, emptied first and removed at the end.
struct Folder {
  fs::path path;
  explicit Folder(const std::string& name)
      : path(fs::path(CLOUDFALL_BINARY_DIR) / "test-tmp" / ("xdmf-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(path)) names.insert(e.path().filename().string());
    return names;
  }
};

// 50 gas particles with a registered scalar and vector, and 3 sinks with the fields the sink plugin
// declares (scalars and the Spin vector).
Particles two_types() {
  Particles p;
  p.declare({"H2Fraction", 1, "1", "molecular hydrogen fraction", true});
  p.declare({"DustVelocity", 3, "code_velocity", "dust drift velocity", true});
  p.resize(50);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.id[i] = 5000000000LL + static_cast<long long>(i);  // beyond int32: ParticleIDs must stay 64-bit
    p.x[i] = 0.01 * i, p.m[i] = 0.02, p.h[i] = 0.1, p.rho[i] = 1 + i, p.T[i] = 10;
  }
  ParticleSet& s = p.of(ParticleType::Sink);
  sink_test::declare_sink_fields(s);
  s.resize(3);
  for (std::size_t i = 0; i < s.size(); ++i) s.id[i] = 6000000000LL + static_cast<long long>(i), s.m[i] = 0.1;
  return p;
}

SnapshotMeta meta_at(double time) {
  SnapshotMeta meta;
  meta.time = time;
  meta.units = cloudfall::testing::cloud_units();
  return meta;
}

// Adds /PartType0/Pair (N x 2 float32), /PartType0/Flags (N int32) and /PartType0/Unit (1 value,
// not per particle) with the HDF5 C API: number types and shapes that write_snapshot does not make.
void add_foreign_datasets(const std::string& path, hsize_t n) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t g = H5Gopen2(f, "/PartType0", H5P_DEFAULT);
  auto add = [&](const char* name, hid_t type, int rank, const hsize_t* dims) {
    const hid_t space = H5Screate_simple(rank, dims, nullptr);
    const hid_t d = H5Dcreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(d >= 0);
    H5Dclose(d);
    H5Sclose(space);
  };
  const hsize_t pair[2] = {n, 2}, flags[1] = {n}, one[1] = {1};
  add("Pair", H5T_IEEE_F32LE, 2, pair);
  add("Flags", H5T_STD_I32LE, 1, flags);
  add("Unit", H5T_IEEE_F64LE, 1, one);
  H5Gclose(g);
  REQUIRE(H5Fclose(f) >= 0);
}

}  // namespace

TEST_CASE("xdmf: a two-type snapshot becomes a spatial collection of Polyvertex grids", "[xdmf]") {
  Folder dir("two-types");
  const std::string h5 = (dir.path / "snapshot_0007.h5").string();
  core::write_snapshot(h5, two_types(), meta_at(0.1));
  add_foreign_datasets(h5, 50);
  core::write_snapshot_xdmf(h5);
  CHECK(dir.entries() == std::set<std::string>{"snapshot_0007.h5", "snapshot_0007.xmf", core::xdmf_vertices_name});

  const Element xdmf = parse_file(dir.path / "snapshot_0007.xmf");
  REQUIRE(xdmf.name == "Xdmf");
  CHECK(xdmf.at("Version") == "3.0");
  const Element& collection = xdmf.one("Domain").one("Grid");
  CHECK(collection.at("GridType") == "Collection");
  CHECK(collection.at("CollectionType") == "Spatial");
  CHECK(std::strtod(collection.one("Time").at("Value").c_str(), nullptr) == 0.1);  // 17 digits: exact
  const auto grids = collection.all("Grid");
  REQUIRE(grids.size() == 2);

  struct Expect {
    std::string name;
    std::size_t n;
    std::map<std::string, std::string> attributes;  // name -> "AttributeType Dimensions NumberType Precision"
  };
  const Expect expect[] = {
      {"PartType0",
       50,
       {{"ParticleIDs", "Scalar 50 Int 8"},
        {"Velocities", "Vector 50 3 Float 8"},
        {"Acceleration", "Vector 50 3 Float 8"},
        {"Masses", "Scalar 50 Float 8"},
        {"SmoothingLength", "Scalar 50 Float 8"},
        {"Density", "Scalar 50 Float 8"},
        {"InternalEnergy", "Scalar 50 Float 8"},
        {"Pressure", "Scalar 50 Float 8"},
        {"Temperature", "Scalar 50 Float 8"},
        {"Potential", "Scalar 50 Float 8"},
        {"SoundSpeed", "Scalar 50 Float 8"},
        {"InternalEnergyRate", "Scalar 50 Float 8"},
        {"H2Fraction", "Scalar 50 Float 8"},
        {"DustVelocity", "Vector 50 3 Float 8"},
        {"Pair", "Matrix 50 2 Float 4"},
        {"Flags", "Scalar 50 Int 4"}}},
      {"PartType3",
       3,
       {{"ParticleIDs", "Scalar 3 Int 8"},
        {"Velocities", "Vector 3 3 Float 8"},
        {"Acceleration", "Vector 3 3 Float 8"},
        {"Masses", "Scalar 3 Float 8"},
        {"Softening", "Scalar 3 Float 8"},
        {"Potential", "Scalar 3 Float 8"},
        {"AccretionRadius", "Scalar 3 Float 8"},
        {"FormationTime", "Scalar 3 Float 8"},
        {"Spin", "Vector 3 3 Float 8"},
        {"AccretedMass", "Scalar 3 Float 8"},
        {"AccretionRate", "Scalar 3 Float 8"}}},
  };
  for (std::size_t k = 0; k < 2; ++k) {
    const Element& g = *grids[k];
    const Expect& e = expect[k];
    const std::string n = std::to_string(e.n);
    INFO(e.name);
    CHECK(g.at("Name") == e.name);
    CHECK(g.at("GridType") == "Uniform");

    const Element& topology = g.one("Topology");
    CHECK(topology.at("TopologyType") == "Polyvertex");
    CHECK(topology.at("NumberOfElements") == n);
    CHECK(topology.at("NodesPerElement") == "1");
    const Element& slab = topology.one("DataItem");  // vertices 0 .. n-1 of xdmf_vertices.h5
    CHECK(slab.at("ItemType") == "HyperSlab");
    CHECK(slab.at("Dimensions") == n);
    const auto parts = slab.all("DataItem");
    REQUIRE(parts.size() == 2);
    CHECK(parts[0]->text == "0 1 " + n);
    CHECK(parts[1]->at("Dimensions") == "50");  // the file holds as many as the largest type
    CHECK(parts[1]->text == std::string(core::xdmf_vertices_name) + ":/VertexIndex");

    const Element& geometry = g.one("Geometry");
    CHECK(geometry.at("GeometryType") == "XYZ");
    CHECK(geometry.one("DataItem").at("Dimensions") == n + " 3");
    CHECK(geometry.one("DataItem").text ==
          "snapshot_0007.h5:/" + e.name + "/Coordinates");  // relative: the folder can move

    std::map<std::string, std::string> got;
    for (const Element* a : g.all("Attribute")) {
      const Element& item = a->one("DataItem");
      CHECK(a->at("Center") == "Node");
      CHECK(item.at("Format") == "HDF");
      CHECK(item.text == "snapshot_0007.h5:/" + e.name + "/" + a->at("Name"));
      got[a->at("Name")] = a->at("AttributeType") + " " + item.at("Dimensions") + " " + item.at("NumberType") + " " +
                           item.at("Precision");
    }
    CHECK(got == e.attributes);  // every per-particle dataset; /PartType0/Unit (one value) left out
  }
}

TEST_CASE("xdmf: the series includes every snapshot in index order, at their times", "[xdmf]") {
  Folder dir("series");
  const Particles p = two_types();
  const int indices[] = {10000, 2, 9999};  // 10000 sorts after 9999, though not as text
  for (int k : indices) core::write_snapshot((dir.path / core::snapshot_name(k)).string(), p, meta_at(k * 0.5));
  std::ofstream(dir.path / "snapshot_0005.xmf") << "<Xdmf/>\n";  // stale: its snapshot is gone
  CHECK(core::write_xdmf_for_folder(dir.path.string()) == 3);

  const Element series = parse_file(dir.path / "snapshots.xmf");
  CHECK(series.at("xmlns:xi") == "http://www.w3.org/2001/XInclude");
  const Element& temporal = series.one("Domain").one("Grid");
  CHECK(temporal.at("GridType") == "Collection");
  CHECK(temporal.at("CollectionType") == "Temporal");
  std::vector<std::string> hrefs;
  for (const Element* inc : temporal.all("xi:include")) {
    hrefs.push_back(inc->at("href"));
    CHECK(inc->at("xpointer") == "xpointer(//Xdmf/Domain/Grid)");
  }
  CHECK(hrefs == std::vector<std::string>{"snapshot_0002.xmf", "snapshot_9999.xmf", "snapshot_10000.xmf"});
  for (int k : indices) {
    const Element x = parse_file(dir.path / fs::path(core::snapshot_name(k)).replace_extension(".xmf"));
    CHECK(std::strtod(x.one("Domain").one("Grid").one("Time").at("Value").c_str(), nullptr) == k * 0.5);
  }
  for (const auto& name : dir.entries()) CHECK_THAT(name, !Contains(".tmp"));

  // a larger snapshot grows the vertex file; the smaller ones' .xmf stay valid (a HyperSlab of its start)
  Particles big = two_types();
  big.resize(80);
  core::write_snapshot((dir.path / core::snapshot_name(3)).string(), big, meta_at(1.5));
  core::write_snapshot_xdmf((dir.path / core::snapshot_name(3)).string());
  const Element x3 = parse_file(dir.path / "snapshot_0003.xmf");
  CHECK(x3.one("Domain")
            .one("Grid")
            .all("Grid")[0]
            ->one("Topology")
            .one("DataItem")
            .all("DataItem")[1]
            ->at("Dimensions") == "80");
  core::update_xdmf_series(dir.path.string());
  CHECK(parse_file(dir.path / "snapshots.xmf").one("Domain").one("Grid").all("xi:include").size() == 4);
}

TEST_CASE("xdmf: errors name the file and leave nothing behind", "[xdmf]") {
  Folder dir("errors");
  const std::string missing = (dir.path / "snapshot_0001.h5").string();
  CHECK_THROWS_AS(core::write_snapshot_xdmf(missing), Error);
  CHECK_THROWS_WITH(core::write_snapshot_xdmf(missing), Contains(missing) && Contains("no such file"));

  std::ofstream(dir.path / "snapshot_0002.h5") << "not HDF5\n";
  CHECK_THROWS_WITH(core::write_snapshot_xdmf((dir.path / "snapshot_0002.h5").string()),
                    Contains("snapshot_0002.h5") && Contains("not an HDF5 file"));
  fs::remove(dir.path / "snapshot_0002.h5");

  CHECK_THROWS_WITH(core::update_xdmf_series(dir.path.string()),
                    Contains((dir.path / "snapshots.xmf").string()) && Contains("no snapshot_NNNN.xmf"));
  CHECK_THROWS_WITH(core::write_xdmf_for_folder(dir.path.string()),
                    Contains(dir.path.string()) && Contains("holds no snapshot"));
  CHECK_THROWS_WITH(core::write_xdmf_for_folder((dir.path / "nowhere").string()), Contains("is not a folder"));

  // a place the .xmf cannot go (a folder of that name: root ignores permissions, rename does not)
  const std::string h5 = (dir.path / "snapshot_0003.h5").string();
  core::write_snapshot(h5, two_types(), meta_at(0));
  fs::create_directory(dir.path / "snapshot_0003.xmf");
  CHECK_THROWS_WITH(core::write_snapshot_xdmf(h5), Contains((dir.path / "snapshot_0003.xmf").string()));
  CHECK(dir.entries() == std::set<std::string>{"snapshot_0003.h5", "snapshot_0003.xmf", core::xdmf_vertices_name});
}
