// Vertex-centred 3-D grid for the multigrid gravity solver (ML91 §6).
//
// Vertex (i, j, k) sits at (x0 + i H, y0 + j H, z0 + k H); values are stored contiguously with i fastest.
// The multigrid hierarchy needs vertex counts of the form n = 2^(L-1) m + 1 (L levels), so that every
// coarse vertex coincides with a fine one and the boundary faces of all levels coincide.
#pragma once

#include <cstddef>
#include <vector>

namespace cloudfall::mg {

// Grid loops go parallel only above this many vertices: the coarse levels of a V-cycle are too small to
// repay a fork/join (and on a loaded machine a spinning team costs far more than the loop).
inline constexpr std::size_t kOmpMinPoints = 1u << 14;

struct Grid3D {
  int nx = 0, ny = 0, nz = 0;
  double H = 1.0;                    // cell width (same on all axes)
  double x0 = 0.0, y0 = 0.0, z0 = 0.0;  // position of vertex (0, 0, 0)
  std::vector<double> v;

  // Set the shape and zero the values; keeps the allocation when it is large enough.
  void resize(int nx_, int ny_, int nz_) {
    nx = nx_;
    ny = ny_;
    nz = nz_;
    v.assign(size(), 0.0);
  }
  // Same shape and geometry as g, values zeroed.
  void like(const Grid3D& g) {
    H = g.H;
    x0 = g.x0;
    y0 = g.y0;
    z0 = g.z0;
    resize(g.nx, g.ny, g.nz);
  }
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny * nz; }
  std::ptrdiff_t sy() const { return nx; }
  std::ptrdiff_t sz() const { return static_cast<std::ptrdiff_t>(nx) * ny; }
  std::size_t idx(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(ny) * k);
  }
  double& operator()(int i, int j, int k) { return v[idx(i, j, k)]; }
  double operator()(int i, int j, int k) const { return v[idx(i, j, k)]; }
  bool on_boundary(int i, int j, int k) const {
    return i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1;
  }
  long long cells() const { return static_cast<long long>(nx - 1) * (ny - 1) * (nz - 1); }
};

}  // namespace cloudfall::mg
