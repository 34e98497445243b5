#include "mass_assignment.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace cloudfall::mg {

namespace {

[[noreturn]] void outside(std::size_t p) {
  throw std::logic_error("mass assignment: particle " + std::to_string(p) + " has kernel support outside the grid");
}

}  // namespace

void MassAssigner::assign(Grid3D& rho, std::size_t n, const std::uint32_t* idx, const double* x, const double* y,
                          const double* z, const double* m) {
  std::fill(rho.v.begin(), rho.v.end(), 0.0);
  const double invH = 1.0 / rho.H, invH3 = invH * invH * invH;
  // Bucket axis: the one with most vertices (a thin disk must not be bucketed across its thickness).
  int axis = 0;
  if (rho.ny > rho.nx) axis = 1;
  if (rho.nz > (axis == 0 ? rho.nx : rho.ny)) axis = 2;
  const int na = axis == 0 ? rho.nx : (axis == 1 ? rho.ny : rho.nz);
  const double a0 = axis == 0 ? rho.x0 : (axis == 1 ? rho.y0 : rho.z0);
  const double* pa = axis == 0 ? x : (axis == 1 ? y : z);
  const int nb = na - 3;  // possible first-vertex indices 0 .. na-4
  key_.resize(n);
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad)
  for (std::size_t q = 0; q < n; ++q) {
    const std::size_t p = idx ? idx[q] : q;
    const double s = (pa[p] - a0) * invH;
    double w[4];
    const int f = (s > -1.0 && s < na) ? bspline_weights(s, w) : -1;
    if (f < 0 || f >= nb) {
      bad = true;
      key_[q] = 0;
    } else {
      key_[q] = static_cast<std::uint32_t>(f);
    }
  }
  if (bad)
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t p = idx ? idx[q] : q;
      const double s = (pa[p] - a0) * invH;
      if (!(s >= 1.0 && s < na - 2.0)) outside(p);
    }
  // Stable counting sort by bucket.
  start_.assign(static_cast<std::size_t>(nb) + 1, 0);
  for (std::size_t q = 0; q < n; ++q) ++start_[key_[q] + 1];
  for (int b = 0; b < nb; ++b) start_[b + 1] += start_[b];
  order_.resize(n);
  {
    std::vector<std::size_t> pos(start_.begin(), start_.end() - 1);
    for (std::size_t q = 0; q < n; ++q) order_[pos[key_[q]]++] = static_cast<std::uint32_t>(q);
  }
  const std::ptrdiff_t sy = rho.sy(), sz = rho.sz();
  const int nx = rho.nx, ny = rho.ny, nz = rho.nz;
  for (int phase = 0; phase < 4; ++phase) {
    bool bad_phase = false;
#pragma omp parallel for schedule(dynamic, 1) reduction(|| : bad_phase)
    for (int b = phase; b < nb; b += 4) {
      for (std::size_t o = start_[b]; o < start_[b + 1]; ++o) {
        const std::size_t q = order_[o];
        const std::size_t p = idx ? idx[q] : q;
        double wx[4], wy[4], wz[4];
        const double sx_ = (x[p] - rho.x0) * invH, sy_ = (y[p] - rho.y0) * invH, sz_ = (z[p] - rho.z0) * invH;
        if (!(sx_ >= 1.0 && sx_ < nx - 2.0 && sy_ >= 1.0 && sy_ < ny - 2.0 && sz_ >= 1.0 && sz_ < nz - 2.0)) {
          bad_phase = true;
          continue;
        }
        const int i0 = bspline_weights(sx_, wx), j0 = bspline_weights(sy_, wy), k0 = bspline_weights(sz_, wz);
        const double mm = m[p] * invH3;
        double* base = &rho.v[rho.idx(i0, j0, k0)];
        for (int c = 0; c < 4; ++c)
          for (int bb = 0; bb < 4; ++bb) {
            double* row = base + c * sz + bb * sy;
            const double wzy = mm * wz[c] * wy[bb];
            row[0] += wzy * wx[0];
            row[1] += wzy * wx[1];
            row[2] += wzy * wx[2];
            row[3] += wzy * wx[3];
          }
      }
    }
    if (bad_phase)
      for (std::size_t q = 0; q < n; ++q) {
        const std::size_t p = idx ? idx[q] : q;
        const double sx_ = (x[p] - rho.x0) * invH, sy_ = (y[p] - rho.y0) * invH, sz_ = (z[p] - rho.z0) * invH;
        if (!(sx_ >= 1.0 && sx_ < nx - 2.0 && sy_ >= 1.0 && sy_ < ny - 2.0 && sz_ >= 1.0 && sz_ < nz - 2.0))
          outside(p);
      }
  }
}

void interpolate_field4(const Grid3D& g, const std::vector<double>& field4, std::size_t n, const std::uint32_t* idx,
                        const double* x, const double* y, const double* z, double* ax, double* ay, double* az,
                        double* phi, bool accumulate, const std::uint32_t* order, const std::uint8_t* active) {
  const double invH = 1.0 / g.H;
  const std::ptrdiff_t sy = 4 * g.sy(), sz = 4 * g.sz();
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad)
  for (std::size_t o = 0; o < n; ++o) {
    const std::size_t q = order ? order[o] : o;
    const std::size_t p = idx ? idx[q] : q;
    if (active && !active[p]) continue;
    const double sx_ = (x[p] - g.x0) * invH, sy_ = (y[p] - g.y0) * invH, sz_ = (z[p] - g.z0) * invH;
    if (!(sx_ >= 1.0 && sx_ < nx - 2.0 && sy_ >= 1.0 && sy_ < ny - 2.0 && sz_ >= 1.0 && sz_ < nz - 2.0)) {
      bad = true;
      continue;
    }
    double wx[4], wy[4], wz[4];
    const int i0 = bspline_weights(sx_, wx), j0 = bspline_weights(sy_, wy), k0 = bspline_weights(sz_, wz);
    const double* base = &field4[4 * g.idx(i0, j0, k0)];
    double gx = 0, gy = 0, gz = 0, ph = 0;
    for (int c = 0; c < 4; ++c)
      for (int b = 0; b < 4; ++b) {
        const double* row = base + c * sz + b * sy;
        const double wzy = wz[c] * wy[b];
        for (int a = 0; a < 4; ++a) {
          const double w = wzy * wx[a];
          gx += w * row[4 * a];
          gy += w * row[4 * a + 1];
          gz += w * row[4 * a + 2];
          ph += w * row[4 * a + 3];
        }
      }
    if (accumulate) {
      ax[p] += gx;
      ay[p] += gy;
      az[p] += gz;
    } else {
      ax[p] = gx;
      ay[p] = gy;
      az[p] = gz;
    }
    phi[p] = ph;
  }
  if (bad) throw std::logic_error("interpolation: a particle's kernel support lies outside the grid");
}

}  // namespace cloudfall::mg
