#include "multipole.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cloudfall::mg {

namespace {

inline int packed(int l, int m) { return l * (l + 1) / 2 + m; }

// Regular solid harmonics S_l^m(x, y, z), 0 ≤ m ≤ l ≤ lmax, into out (packed), by the recursion of (MP1):
// S_l^m = [(2l−1) z S_{l−1}^m − (l+m−1) r² S_{l−2}^m] / (l−m), with ca = (2l−1)/(l−m) and cb = (l+m−1)/(l−m)
// tabulated (packed) so that the hot loop has no division.
void solid_harmonics(double x, double y, double z, int lmax, const double* ca, const double* cb,
                     std::complex<double>* out) {
  const double r2 = x * x + y * y + z * z;
  const std::complex<double> w(x, y);
  std::complex<double> smm(1.0, 0.0);  // S_m^m
  for (int m = 0; m <= lmax; ++m) {
    if (m > 0) smm *= -(2.0 * m - 1.0) * w;
    out[packed(m, m)] = smm;
    if (m + 1 <= lmax) out[packed(m + 1, m)] = (2.0 * m + 1.0) * z * smm;
    for (int l = m + 2; l <= lmax; ++l) {
      const int t = packed(l, m);
      out[t] = ca[t] * z * out[packed(l - 1, m)] - cb[t] * r2 * out[packed(l - 2, m)];
    }
  }
}

}  // namespace

void Multipole::set_order(int lmax, double cx, double cy, double cz) {
  if (lmax < 0 || lmax > 40) throw std::invalid_argument("multipole order must be in [0, 40]");
  lmax_ = lmax;
  cx_ = cx;
  cy_ = cy;
  cz_ = cz;
  const int nt = packed(lmax, lmax) + 1;
  ratio_.assign(nt, 1.0);
  ca_.assign(nt, 0.0);
  cb_.assign(nt, 0.0);
  for (int l = 0; l <= lmax; ++l)
    for (int mm = 0; mm + 2 <= l; ++mm) {
      ca_[packed(l, mm)] = (2.0 * l - 1.0) / (l - mm);
      cb_[packed(l, mm)] = (l + mm - 1.0) / (l - mm);
    }
  for (int l = 0; l <= lmax; ++l)
    for (int mm = 1; mm <= l; ++mm) {
      double r = 1.0;  // (l−m)!/(l+m)!
      for (int k = l - mm + 1; k <= l + mm; ++k) r /= k;
      ratio_[packed(l, mm)] = 2.0 * r;
    }
}

void Multipole::compute_from_grid(const Grid3D& rho, double cx, double cy, double cz, int lmax) {
  set_order(lmax, cx, cy, cz);
  const int nt = packed(lmax, lmax) + 1;
  const int nz = rho.nz;
  std::vector<std::complex<double>> partial(static_cast<std::size_t>(nz) * nt, 0.0);
  const double dV = rho.H * rho.H * rho.H;
#pragma omp parallel
  {
    std::vector<std::complex<double>> s(nt);
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < nz; ++k) {
      std::complex<double>* acc = &partial[static_cast<std::size_t>(k) * nt];
      const double z = rho.z0 + k * rho.H - cz;
      for (int j = 0; j < rho.ny; ++j) {
        const double y = rho.y0 + j * rho.H - cy;
        const double* row = &rho.v[rho.idx(0, j, k)];
        for (int i = 0; i < rho.nx; ++i) {
          if (row[i] == 0.0) continue;
          solid_harmonics(rho.x0 + i * rho.H - cx, y, z, lmax, ca_.data(), cb_.data(), s.data());
          const double mv = row[i] * dV;
          for (int t = 0; t < nt; ++t) acc[t] += mv * std::conj(s[t]);
        }
      }
    }
  }
  moments_.assign(nt, 0.0);
  for (int k = 0; k < nz; ++k)
    for (int t = 0; t < nt; ++t) moments_[t] += partial[static_cast<std::size_t>(k) * nt + t];
}

void Multipole::compute(std::size_t n, const std::uint32_t* idx, const double* x, const double* y, const double* z,
                        const double* m, double cx, double cy, double cz, int lmax) {
  set_order(lmax, cx, cy, cz);
  const int nt = packed(lmax, lmax) + 1;
  constexpr std::size_t block = 4096;
  const std::size_t nb = (n + block - 1) / block;
  std::vector<std::complex<double>> partial(nb * nt, 0.0);
#pragma omp parallel
  {
    std::vector<std::complex<double>> s(nt);
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < nb; ++b) {
      std::complex<double>* acc = &partial[b * nt];
      const std::size_t end = std::min(n, (b + 1) * block);
      for (std::size_t q = b * block; q < end; ++q) {
        const std::size_t p = idx ? idx[q] : q;
        solid_harmonics(x[p] - cx, y[p] - cy, z[p] - cz, lmax, ca_.data(), cb_.data(), s.data());
        for (int t = 0; t < nt; ++t) acc[t] += m[p] * std::conj(s[t]);
      }
    }
  }
  moments_.assign(nt, 0.0);
  for (std::size_t b = 0; b < nb; ++b)
    for (int t = 0; t < nt; ++t) moments_[t] += partial[b * nt + t];
}

double Multipole::potential_over_minus_G(double x, double y, double z) const {
  const double dx = x - cx_, dy = y - cy_, dz = z - cz_;
  const double r2 = dx * dx + dy * dy + dz * dz;
  if (r2 <= 0.0) throw std::logic_error("multipole evaluated at its centre");
  // Uninitialised storage (a std::complex array would be zeroed on every call, 14 kB: 75% of this
  // function's time); std::complex<double> is layout-compatible with double[2].
  alignas(16) double raw[2 * (packed(40, 40) + 1)];
  auto* s = reinterpret_cast<std::complex<double>*>(raw);
  solid_harmonics(dx, dy, dz, lmax_, ca_.data(), cb_.data(), s);
  const double inv_r2 = 1.0 / r2;
  double inv_r2l1 = 1.0 / std::sqrt(r2);  // 1/r^{2l+1}
  double sum = 0.0;
  for (int l = 0; l <= lmax_; ++l) {
    double term = 0.0;
    for (int mm = 0; mm <= l; ++mm) {
      const int t = packed(l, mm);
      term += ratio_[t] * (moments_[t].real() * s[t].real() - moments_[t].imag() * s[t].imag());
    }
    sum += term * inv_r2l1;
    inv_r2l1 *= inv_r2;
  }
  return sum;  // φ = −G × sum, (MP1)
}

}  // namespace cloudfall::mg
