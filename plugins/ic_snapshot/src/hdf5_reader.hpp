// Read-only access to one HDF5 file by path ("/Header", "/PartType0/Masses"): attributes and
// datasets of any numeric type, converted by HDF5 itself to double or int64 as they are read, so
// that float32 and float64 files read alike. HDF5's own printing of its error stack is off while a
// reader exists; every failure is a FileProblem whose message names the file and the object.
// The plugin reports a FileProblem at its run-file key (`file` unless the problem is one a
// parameter chose, e.g. `types` or `thermal`).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cloudfall::snapshot_ic {

struct FileProblem : std::runtime_error {
  explicit FileProblem(const std::string& message, std::string run_file_key = "file")
      : std::runtime_error(message), key(std::move(run_file_key)) {}
  std::string key;
};

// What a dataset holds: rank, extent of its first two dimensions, and its stored type.
struct DatasetShape {
  int rank = 0;
  std::uint64_t rows = 0;     // first dimension
  std::uint64_t columns = 1;  // second dimension (1 for rank 1)
  bool integer = false;       // stored as integers (else floating point)
  std::size_t bytes = 0;      // size of one stored value
  std::string type() const;   // "float32", "float64", "int64", ...
};

class Hdf5Reader {
 public:
  // Throws FileProblem: no such file, a folder, not an HDF5 file, or unreadable.
  explicit Hdf5Reader(const std::string& path);
  ~Hdf5Reader();
  Hdf5Reader(const Hdf5Reader&) = delete;
  Hdf5Reader& operator=(const Hdf5Reader&) = delete;

  const std::string& path() const { return path_; }
  // "'file.h5': <what>" — the prefix of every message about this file.
  std::string about(const std::string& what) const;

  bool has(const std::string& object) const;  // a group or dataset exists at this path
  bool has_attribute(const std::string& object, const std::string& name) const;
  // A numeric attribute, scalar or one-dimensional, as doubles (integers convert exactly up to 2^53).
  std::vector<double> reals(const std::string& object, const std::string& name) const;
  // A numeric attribute that must hold exactly one value.
  double real(const std::string& object, const std::string& name) const;
  // A string attribute (fixed or variable length), or a one-element array of one.
  std::string text(const std::string& object, const std::string& name) const;

  // The names of the datasets directly in `group`, in name order (none when there is no such group).
  std::vector<std::string> datasets(const std::string& group) const;
  DatasetShape shape(const std::string& dataset) const;
  std::vector<double> read_reals(const std::string& dataset) const;         // every value, row-major
  std::vector<std::int64_t> read_integers(const std::string& dataset) const;  // every value, row-major

 private:
  std::string path_;
  hid_t file_ = -1;
  H5E_auto2_t saved_handler_ = nullptr;  // HDF5's error printing, restored by the destructor
  void* saved_data_ = nullptr;
};

}  // namespace cloudfall::snapshot_ic
