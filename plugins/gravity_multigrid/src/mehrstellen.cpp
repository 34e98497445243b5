#include "mehrstellen.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cloudfall::mg {

namespace {

// Sums of the 6 face and 12 edge neighbours of the vertex at p (strides sy, sz).
inline void neighbour_sums(const double* p, std::ptrdiff_t sy, std::ptrdiff_t sz, double& faces, double& edges) {
  faces = p[-1] + p[1] + p[-sy] + p[sy] + p[-sz] + p[sz];
  edges = p[-1 - sy] + p[1 - sy] + p[-1 + sy] + p[1 + sy]      // xy edges
          + p[-1 - sz] + p[1 - sz] + p[-1 + sz] + p[1 + sz]    // xz edges
          + p[-sy - sz] + p[sy - sz] + p[-sy + sz] + p[sy + sz];  // yz edges
}

void zero_boundary(Grid3D& g) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
#pragma omp parallel for schedule(static) if (g.size() >= kOmpMinPoints)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j) {
      double* row = &g.v[g.idx(0, j, k)];
      if (k == 0 || k == nz - 1 || j == 0 || j == ny - 1) {
        std::fill(row, row + nx, 0.0);
      } else {
        row[0] = 0.0;
        row[nx - 1] = 0.0;
      }
    }
}

}  // namespace

void mehrstellen_rhs(const Grid3D& rho, double four_pi_G, Grid3D& rhs) {
  rhs.like(rho);
  const std::ptrdiff_t sy = rho.sy(), sz = rho.sz();
  const int nx = rho.nx, ny = rho.ny, nz = rho.nz;
#pragma omp parallel for schedule(static) if (rho.size() >= kOmpMinPoints)
  for (int k = 1; k < nz - 1; ++k)
    for (int j = 1; j < ny - 1; ++j) {
      const std::size_t base = rho.idx(0, j, k);
      const double* p = rho.v.data() + base;
      double* out = rhs.v.data() + base;
      for (int i = 1; i < nx - 1; ++i) {
        const double* q = p + i;
        const double faces = q[-1] + q[1] + q[-sy] + q[sy] + q[-sz] + q[sz];
        out[i] = four_pi_G * (0.5 * q[0] + faces / 12.0);  // (M1) right side
      }
    }
}

void mehrstellen_residual(const Grid3D& u, const Grid3D& f, Grid3D& r) {
  if (r.nx != u.nx || r.ny != u.ny || r.nz != u.nz) r.like(u);
  const std::ptrdiff_t sy = u.sy(), sz = u.sz();
  const double c = 1.0 / (6.0 * u.H * u.H);
  const int nx = u.nx, ny = u.ny, nz = u.nz;
#pragma omp parallel for schedule(static) if (u.size() >= kOmpMinPoints)
  for (int k = 1; k < nz - 1; ++k)
    for (int j = 1; j < ny - 1; ++j) {
      const std::size_t base = u.idx(0, j, k);
      const double* p = u.v.data() + base;
      const double* fp = f.v.data() + base;
      double* out = r.v.data() + base;
      for (int i = 1; i < nx - 1; ++i) {
        double faces, edges;
        neighbour_sums(p + i, sy, sz, faces, edges);
        out[i] = fp[i] - c * (2.0 * faces + edges - 24.0 * p[i]);
      }
    }
  zero_boundary(r);
}

double mehrstellen_max_residual(const Grid3D& u, const Grid3D& f) {
  const std::ptrdiff_t sy = u.sy(), sz = u.sz();
  const double c = 1.0 / (6.0 * u.H * u.H);
  const int nx = u.nx, ny = u.ny, nz = u.nz;
  double mx = 0.0;
#pragma omp parallel for schedule(static) reduction(max : mx) if (u.size() >= kOmpMinPoints)
  for (int k = 1; k < nz - 1; ++k)
    for (int j = 1; j < ny - 1; ++j) {
      const std::size_t base = u.idx(0, j, k);
      const double* p = u.v.data() + base;
      const double* fp = f.v.data() + base;
      for (int i = 1; i < nx - 1; ++i) {
        double faces, edges;
        neighbour_sums(p + i, sy, sz, faces, edges);
        mx = std::max(mx, std::abs(fp[i] - c * (2.0 * faces + edges - 24.0 * p[i])));
      }
    }
  return mx;
}

double mehrstellen_smooth(Grid3D& u, const Grid3D& f, double omega) {
  const std::ptrdiff_t sy = u.sy(), sz = u.sz();
  const double h2x6 = 6.0 * u.H * u.H;
  const int nx = u.nx, ny = u.ny, nz = u.nz;
  double mx = 0.0;
  for (int colour = 0; colour < 4; ++colour) {
#pragma omp parallel for schedule(static) reduction(max : mx) if (u.size() >= kOmpMinPoints)
    for (int k = 1; k < nz - 1; ++k) {
      const int pi = (colour & 1) ^ (k & 1);         // required parity of i
      const int pj = ((colour >> 1) & 1) ^ (k & 1);  // required parity of j
      for (int j = (pj ? 1 : 2); j < ny - 1; j += 2) {
        const std::size_t base = u.idx(0, j, k);
        double* p = u.v.data() + base;
        const double* fp = f.v.data() + base;
        for (int i = (pi ? 1 : 2); i < nx - 1; i += 2) {
          double faces, edges;
          neighbour_sums(p + i, sy, sz, faces, edges);
          // (M1) solved for φ₀: φ₀ = (2 Σ_faces + Σ_edges − 6H² f) / 24
          const double gs = (2.0 * faces + edges - h2x6 * fp[i]) / 24.0;
          const double d = omega * (gs - p[i]);
          p[i] += d;
          mx = std::max(mx, std::abs(d));
        }
      }
    }
  }
  return mx;
}

void b_spline_sharpen(Grid3D& g, Grid3D& tmp, int order) {
  if (order <= 0) return;
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  // taps (c, b, a, b, c)
  const double a = order == 1 ? 4.0 / 3.0 : 181.0 / 120.0;
  const double b = order == 1 ? -1.0 / 6.0 : -17.0 / 60.0;
  const double c = order == 1 ? 0.0 : 7.0 / 240.0;
  const int w = order == 1 ? 1 : 2;  // half-width
  tmp.like(g);
  for (int axis = 0; axis < 3; ++axis) {
    const std::ptrdiff_t s = axis == 0 ? 1 : (axis == 1 ? g.sy() : g.sz());
    const int n_axis = axis == 0 ? nx : (axis == 1 ? ny : nz);
#pragma omp parallel for schedule(static) if (g.size() >= kOmpMinPoints)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::size_t base = g.idx(0, j, k);
        const double* p = g.v.data() + base;
        double* o = tmp.v.data() + base;
        if (axis == 0) {
          for (int i = 0; i < nx; ++i)
            o[i] = (i < w || i >= nx - w) ? p[i]
                                          : a * p[i] + b * (p[i - 1] + p[i + 1]) + (w == 2 ? c * (p[i - 2] + p[i + 2]) : 0.0);
        } else {
          const int line_pos = axis == 1 ? j : k;  // position along the filtered axis
          if (line_pos < w || line_pos >= n_axis - w) {
            std::copy(p, p + nx, o);
            continue;
          }
          for (int i = 0; i < nx; ++i)
            o[i] = a * p[i] + b * (p[i - s] + p[i + s]) + (w == 2 ? c * (p[i - 2 * s] + p[i + 2 * s]) : 0.0);
        }
      }
    g.v.swap(tmp.v);
  }
}

}  // namespace cloudfall::mg
