#include "hdf5_reader.hpp"

#include <algorithm>
#include <filesystem>

namespace cloudfall::snapshot_ic {

namespace {

// An identifier closed by its own H5?close when the scope ends.
template <herr_t (*Close)(hid_t)>
struct Owned {
  hid_t id;
  explicit Owned(hid_t i) : id(i) {}
  ~Owned() {
    if (id >= 0) Close(id);
  }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
};
using OwnedAttribute = Owned<H5Aclose>;
using OwnedDataset = Owned<H5Dclose>;
using OwnedSpace = Owned<H5Sclose>;
using OwnedType = Owned<H5Tclose>;

std::string object_name(const std::string& object, const std::string& attribute) {
  return "attribute '" + (object == "/" ? "" : object) + "/" + attribute + "'";
}

}  // namespace

std::string DatasetShape::type() const {
  return (integer ? "int" : "float") + std::to_string(8 * bytes);
}

Hdf5Reader::Hdf5Reader(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) throw FileProblem(about("no such file"));
  if (fs::is_directory(st)) throw FileProblem(about("is a folder, not a file"));
  H5Eget_auto2(H5E_DEFAULT, &saved_handler_, &saved_data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const htri_t hdf5 = H5Fis_hdf5(path.c_str());
  if (hdf5 <= 0) {
    H5Eset_auto2(H5E_DEFAULT, saved_handler_, saved_data_);
    throw FileProblem(about(hdf5 == 0 ? "not an HDF5 file" : "cannot be read"));
  }
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file_ < 0) {
    H5Eset_auto2(H5E_DEFAULT, saved_handler_, saved_data_);
    throw FileProblem(about("HDF5 cannot open it"));
  }
}

Hdf5Reader::~Hdf5Reader() {
  if (file_ >= 0) H5Fclose(file_);
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, saved_handler_, saved_data_);
}

std::string Hdf5Reader::about(const std::string& what) const { return "'" + path_ + "': " + what; }

bool Hdf5Reader::has(const std::string& object) const {
  if (object == "/") return true;
  // H5Lexists fails on a missing intermediate group, so test each prefix in turn.
  for (std::size_t slash = object.find('/', 1);; slash = object.find('/', slash + 1)) {
    const std::string prefix = object.substr(0, slash);
    if (H5Lexists(file_, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
  }
}

std::vector<std::string> Hdf5Reader::datasets(const std::string& group) const {
  std::vector<std::string> names;
  if (!has(group)) return names;
  hsize_t idx = 0;
  const herr_t status = H5Literate_by_name(
      file_, group.c_str(), H5_INDEX_NAME, H5_ITER_INC, &idx,
      [](hid_t g, const char* name, const H5L_info_t*, void* out) -> herr_t {
        H5O_info_t info;
        if (H5Oget_info_by_name(g, name, &info, H5P_DEFAULT) >= 0 && info.type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names, H5P_DEFAULT);
  if (status < 0) throw FileProblem(about("cannot list the group '" + group + "'"));
  return names;
}

bool Hdf5Reader::has_attribute(const std::string& object, const std::string& name) const {
  return has(object) && H5Aexists_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<double> Hdf5Reader::reals(const std::string& object, const std::string& name) const {
  const std::string what = object_name(object, name);
  if (!has_attribute(object, name)) throw FileProblem(about("no " + what));
  OwnedAttribute a(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  OwnedType type(H5Aget_type(a.id));
  const H5T_class_t c = H5Tget_class(type.id);
  if (c != H5T_INTEGER && c != H5T_FLOAT) throw FileProblem(about(what + " is not a number"));
  OwnedSpace space(H5Aget_space(a.id));
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  std::vector<double> v(static_cast<std::size_t>(n > 0 ? n : 0));
  if (!v.empty() && H5Aread(a.id, H5T_NATIVE_DOUBLE, v.data()) < 0) throw FileProblem(about("cannot read " + what));
  return v;
}

double Hdf5Reader::real(const std::string& object, const std::string& name) const {
  const std::vector<double> v = reals(object, name);
  if (v.size() != 1)
    throw FileProblem(about(object_name(object, name) + " has " + std::to_string(v.size()) + " values, expected one"));
  return v[0];
}

std::string Hdf5Reader::text(const std::string& object, const std::string& name) const {
  const std::string what = object_name(object, name);
  if (!has_attribute(object, name)) throw FileProblem(about("no " + what));
  OwnedAttribute a(H5Aopen_by_name(file_, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  OwnedType type(H5Aget_type(a.id));
  if (H5Tget_class(type.id) != H5T_STRING) throw FileProblem(about(what + " is not a string"));
  OwnedSpace space(H5Aget_space(a.id));
  if (H5Sget_simple_extent_npoints(space.id) != 1) throw FileProblem(about(what + " is not a single string"));
  if (H5Tis_variable_str(type.id) > 0) {
    char* s = nullptr;
    if (H5Aread(a.id, type.id, &s) < 0) throw FileProblem(about("cannot read " + what));
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  std::string buf(H5Tget_size(type.id), '\0');
  if (H5Aread(a.id, type.id, buf.data()) < 0) throw FileProblem(about("cannot read " + what));
  buf.resize(std::min(buf.size(), buf.find('\0')));  // null-terminated or -padded
  while (!buf.empty() && buf.back() == ' ') buf.pop_back();  // space-padded
  return buf;
}

DatasetShape Hdf5Reader::shape(const std::string& dataset) const {
  if (!has(dataset)) throw FileProblem(about("no dataset '" + dataset + "'"));
  OwnedDataset d(H5Dopen2(file_, dataset.c_str(), H5P_DEFAULT));
  if (d.id < 0) throw FileProblem(about("'" + dataset + "' is not a dataset"));
  OwnedType type(H5Dget_type(d.id));
  OwnedSpace space(H5Dget_space(d.id));
  DatasetShape s;
  const H5T_class_t c = H5Tget_class(type.id);
  if (c != H5T_INTEGER && c != H5T_FLOAT) throw FileProblem(about("dataset '" + dataset + "' does not hold numbers"));
  s.integer = c == H5T_INTEGER;
  s.bytes = H5Tget_size(type.id);
  s.rank = H5Sget_simple_extent_ndims(space.id);
  if (s.rank >= 1 && s.rank <= 2) {
    hsize_t dims[2] = {0, 1};
    H5Sget_simple_extent_dims(space.id, dims, nullptr);
    s.rows = dims[0];
    s.columns = dims[1];
  }
  return s;
}

namespace {

template <class T>
std::vector<T> read_all(const Hdf5Reader& r, hid_t file, const std::string& dataset, hid_t memory_type) {
  const DatasetShape s = r.shape(dataset);
  std::vector<T> v(static_cast<std::size_t>(s.rows * s.columns));
  OwnedDataset d(H5Dopen2(file, dataset.c_str(), H5P_DEFAULT));
  if (!v.empty() && H5Dread(d.id, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw FileProblem(r.about("cannot read dataset '" + dataset + "'"));
  return v;
}

}  // namespace

std::vector<double> Hdf5Reader::read_reals(const std::string& dataset) const {
  return read_all<double>(*this, file_, dataset, H5T_NATIVE_DOUBLE);
}

std::vector<std::int64_t> Hdf5Reader::read_integers(const std::string& dataset) const {
  return read_all<std::int64_t>(*this, file_, dataset, H5T_NATIVE_INT64);
}

}  // namespace cloudfall::snapshot_ic
