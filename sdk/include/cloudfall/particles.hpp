// The particle store: structure of arrays, double precision, owned by the core.
// Hot loops read the raw contiguous arrays (x.data(), ...), never per-particle objects.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cloudfall/export.hpp"

namespace cloudfall {

// A per-particle field a module adds to the fixed set; written to snapshots when `output`.
struct CLOUDFALL_API FieldInfo {
  std::string name;        // snapshot dataset name, e.g. "H2DissociationFraction"
  int components = 1;      // 1 (scalar) or 3 (vector, stored interleaved: x0 y0 z0 x1 y1 z1 ...)
  std::string unit;        // physical unit of the stored value, e.g. "K", "1", "code_length"
  std::string doc;         // one line
  bool output = true;
};

// Periodic box for tests that need one (shock tubes); clouds and disks have open boundaries.
struct CLOUDFALL_API Domain {
  bool periodic[3] = {false, false, false};
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  double length(int d) const { return hi[d] - lo[d]; }
};

class CLOUDFALL_API Particles {
 public:
  Particles();
  ~Particles();

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);  // resizes the fixed and the registered fields

  // Registered fields: declare before the initial conditions allocate; then look up by name.
  void declare(const FieldInfo& info);
  bool has_field(const std::string& name) const;
  double* field(const std::string& name);  // n * components contiguous values
  const double* field(const std::string& name) const;
  const std::vector<FieldInfo>& extra_fields() const { return extra_info_; }

  // The fixed fields (code units unless noted).
  std::vector<std::int64_t> id;
  std::vector<double> x, y, z;     // position
  std::vector<double> vx, vy, vz;  // velocity
  std::vector<double> ax, ay, az;  // acceleration (hydro + gravity)
  std::vector<double> m;           // mass
  std::vector<double> h;           // smoothing length
  std::vector<double> rho;         // density
  std::vector<double> u;           // specific internal energy
  std::vector<double> dudt;        // its rate (the SPH sum Q of eq. 5.1 when cooling is implicit)
  std::vector<double> P;           // pressure
  std::vector<double> cs;          // sound speed
  std::vector<double> T;           // temperature [K]
  std::vector<double> phi;         // gravitational potential (specific)

  Domain domain;

 private:
  std::vector<FieldInfo> extra_info_;
  std::vector<std::vector<double>> extra_data_;
};

}  // namespace cloudfall
