#include "grid_transfer.hpp"

#include <cmath>

#include <array>
#include <stdexcept>
#include <vector>

namespace cloudfall::mg {

void restrict_full_weighting(const Grid3D& fine, Grid3D& coarse) {
  const int nx = coarse.nx, ny = coarse.ny, nz = coarse.nz;
  const std::ptrdiff_t sy = fine.sy(), sz = fine.sz();
  static constexpr double w[3] = {0.25, 0.5, 0.25};
#pragma omp parallel for schedule(static) if (fine.size() >= kOmpMinPoints)
  for (int K = 0; K < nz; ++K)
    for (int J = 0; J < ny; ++J) {
      double* out = &coarse.v[coarse.idx(0, J, K)];
      if (K == 0 || K == nz - 1 || J == 0 || J == ny - 1) {
        for (int I = 0; I < nx; ++I) out[I] = 0.0;
        continue;
      }
      out[0] = out[nx - 1] = 0.0;
      for (int I = 1; I < nx - 1; ++I) {
        const double* p = &fine.v[fine.idx(2 * I, 2 * J, 2 * K)];
        double s = 0.0;
        for (int c = -1; c <= 1; ++c)
          for (int b = -1; b <= 1; ++b) {
            const double* q = p + c * sz + b * sy;
            s += w[c + 1] * w[b + 1] * (0.25 * q[-1] + 0.5 * q[0] + 0.25 * q[1]);
          }
        out[I] = s;
      }
    }
}

void prolong_linear_add(const Grid3D& coarse, Grid3D& fine) {
  const int nx = fine.nx, ny = fine.ny, nz = fine.nz;
#pragma omp parallel for schedule(static) if (fine.size() >= kOmpMinPoints)
  for (int k = 1; k < nz - 1; ++k) {
    const int K0 = k / 2, K1 = (k + 1) / 2;  // equal when k is even
    for (int j = 1; j < ny - 1; ++j) {
      const int J0 = j / 2, J1 = (j + 1) / 2;
      const double* c00 = &coarse.v[coarse.idx(0, J0, K0)];
      const double* c10 = &coarse.v[coarse.idx(0, J1, K0)];
      const double* c01 = &coarse.v[coarse.idx(0, J0, K1)];
      const double* c11 = &coarse.v[coarse.idx(0, J1, K1)];
      double* out = &fine.v[fine.idx(0, j, k)];
      for (int i = 1; i < nx - 1; ++i) {
        const int I0 = i / 2, I1 = (i + 1) / 2;
        const double s = c00[I0] + c00[I1] + c10[I0] + c10[I1] + c01[I0] + c01[I1] + c11[I0] + c11[I1];
        out[i] += 0.125 * s;  // trilinear: the average of the 8 (possibly repeated) enclosing coarse vertices
      }
    }
  }
}

void inject_boundary(const Grid3D& fine, Grid3D& coarse) {
  const int nx = coarse.nx, ny = coarse.ny, nz = coarse.nz;
#pragma omp parallel for schedule(static) if (coarse.size() >= kOmpMinPoints)
  for (int K = 0; K < nz; ++K)
    for (int J = 0; J < ny; ++J)
      for (int I = 0; I < nx; ++I)
        if (coarse.on_boundary(I, J, K)) coarse(I, J, K) = fine(2 * I, 2 * J, 2 * K);
}

namespace {

// For each fine index along one axis: the first coarse index and 4 weights (unused weights 0).
struct Stencil1D {
  std::vector<int> first;
  std::vector<std::array<double, 4>> w;
  std::vector<int> count;  // number of coarse vertices used (1 = coincident vertex)
};

Stencil1D cubic_stencil(int n_fine, int offset, int n_coarse) {
  Stencil1D s;
  s.first.resize(n_fine);
  s.w.resize(n_fine);
  if (offset < 0 || offset + (n_fine - 1) / 2 + ((n_fine - 1) % 2) > n_coarse - 1)
    throw std::logic_error("interpolate_cubic: fine grid not inside coarse grid");
  if (n_coarse < 2) throw std::logic_error("interpolate_cubic: coarse axis needs at least 2 vertices");
  for (int i = 0; i < n_fine; ++i) {
    const int I = offset + i / 2;
    if (i % 2 == 0) {
      s.first[i] = I;
      s.w[i] = {1.0, 0.0, 0.0, 0.0};
    } else if (n_coarse == 2) {
      s.first[i] = 0;
      s.w[i] = {0.5, 0.5, 0.0, 0.0};  // too short for a cubic: linear
    } else if (n_coarse == 3) {
      s.first[i] = 0;  // quadratic through the three vertices
      s.w[i] = I == 0 ? std::array<double, 4>{3.0 / 8, 6.0 / 8, -1.0 / 8, 0.0} : std::array<double, 4>{-1.0 / 8, 6.0 / 8, 3.0 / 8, 0.0};
    } else if (I - 1 >= 0 && I + 2 <= n_coarse - 1) {
      s.first[i] = I - 1;
      s.w[i] = {-1.0 / 16, 9.0 / 16, 9.0 / 16, -1.0 / 16};  // cubic Lagrange at the midpoint
    } else if (I - 1 < 0) {
      s.first[i] = I;
      s.w[i] = {5.0 / 16, 15.0 / 16, -5.0 / 16, 1.0 / 16};  // one-sided cubic, nodes I..I+3, x = I + ½
    } else {
      s.first[i] = I - 2;
      s.w[i] = {1.0 / 16, -5.0 / 16, 15.0 / 16, 5.0 / 16};  // mirror image, nodes I-2..I+1
    }
  }
  s.count.resize(n_fine);
  for (int i = 0; i < n_fine; ++i) {
    int c = 4;
    while (c > 1 && s.w[i][c - 1] == 0.0) --c;
    s.count[i] = c;
  }
  return s;
}

}  // namespace

namespace {

// The three separable passes: dst = (sz ∘ sy ∘ sx)(src); t1, t2 scratch.
void apply_stencils(const Grid3D& coarse, const Stencil1D& sx, const Stencil1D& sy, const Stencil1D& sz, Grid3D& fine,
                    bool interior_only, Grid3D& t1, Grid3D& t2) {
  const int fnx = fine.nx, fny = fine.ny, fnz = fine.nz, cny = coarse.ny, cnz = coarse.nz;
  // pass 1: along x, t1(i, J, K)
  t1.resize(fnx, cny, cnz);
#pragma omp parallel for schedule(static) if (t1.size() >= kOmpMinPoints)
  for (int K = 0; K < cnz; ++K)
    for (int J = 0; J < cny; ++J) {
      const double* c = &coarse.v[coarse.idx(0, J, K)];
      double* o = &t1.v[t1.idx(0, J, K)];
      for (int i = 0; i < fnx; ++i) {
        const double* q = c + sx.first[i];
        const auto& w = sx.w[i];
        double v = 0.0;
        for (int t = 0; t < sx.count[i]; ++t) v += w[t] * q[t];
        o[i] = v;
      }
    }
  // pass 2: along y, t2(i, j, K)
  t2.resize(fnx, fny, cnz);
#pragma omp parallel for schedule(static) if (t2.size() >= kOmpMinPoints)
  for (int K = 0; K < cnz; ++K)
    for (int j = 0; j < fny; ++j) {
      const auto& w = sy.w[j];
      const int J = sy.first[j];
      double* o = &t2.v[t2.idx(0, j, K)];
      const int nt = sy.count[j];
      for (int i = 0; i < fnx; ++i) o[i] = 0.0;
      for (int t = 0; t < nt; ++t) {
        const double* q = &t1.v[t1.idx(0, J + t, K)];
        for (int i = 0; i < fnx; ++i) o[i] += w[t] * q[i];
      }
    }
  // pass 3: along z, into fine
#pragma omp parallel for schedule(static) if (fine.size() >= kOmpMinPoints)
  for (int k = 0; k < fnz; ++k) {
    const auto& w = sz.w[k];
    const int K = sz.first[k];
    const int nt = sz.count[k];
    for (int j = 0; j < fny; ++j) {
      double* o = &fine.v[fine.idx(0, j, k)];
      const bool bj = (j == 0 || j == fny - 1 || k == 0 || k == fnz - 1);
      for (int i = 0; i < fnx; ++i) {
        if (interior_only && (bj || i == 0 || i == fnx - 1)) continue;
        double s = 0.0;
        for (int t = 0; t < nt; ++t) s += w[t] * t2.v[t2.idx(i, j, K + t)];
        o[i] = s;
      }
    }
  }
}

}  // namespace

void interpolate_cubic(const Grid3D& coarse, int ox, int oy, int oz, Grid3D& fine, bool interior_only, Grid3D& t1,
                       Grid3D& t2) {
  apply_stencils(coarse, cubic_stencil(fine.nx, ox, coarse.nx), cubic_stencil(fine.ny, oy, coarse.ny),
                 cubic_stencil(fine.nz, oz, coarse.nz), fine, interior_only, t1, t2);
}

namespace {

// Four-point Lagrange weights at the positions x0 + i H of n_dst vertices on a lattice with
// vertices at s0 + I Hs (I = 0 … n_src − 1); nodes outside it are left out (the field is 0 there).
Stencil1D lagrange_stencil(int n_dst, double x0, double H, int n_src, double s0, double Hs) {
  Stencil1D s;
  s.first.assign(n_dst, 0);
  s.w.assign(n_dst, {0.0, 0.0, 0.0, 0.0});
  s.count.assign(n_dst, 0);
  for (int i = 0; i < n_dst; ++i) {
    const double u = (x0 + i * H - s0) / Hs;
    const double I = std::floor(u), t = u - I;
    const double w[4] = {-t * (t - 1) * (t - 2) / 6, (t + 1) * (t - 1) * (t - 2) / 2, -(t + 1) * t * (t - 2) / 2,
                         (t + 1) * t * (t - 1) / 6};
    if (!(std::abs(I) < 1e9)) continue;
    const int lo = static_cast<int>(I) - 1;
    const int first = std::max(lo, 0), last = std::min(lo + 3, n_src - 1);
    if (last < first) continue;
    s.first[i] = first;
    s.count[i] = last - first + 1;
    for (int q = first; q <= last; ++q) s.w[i][q - first] = w[q - lo];
  }
  return s;
}

}  // namespace

void interpolate_cubic_onto(const Grid3D& src, Grid3D& dst, Grid3D& t1, Grid3D& t2) {
  apply_stencils(src, lagrange_stencil(dst.nx, dst.x0, dst.H, src.nx, src.x0, src.H),
                 lagrange_stencil(dst.ny, dst.y0, dst.H, src.ny, src.y0, src.H),
                 lagrange_stencil(dst.nz, dst.z0, dst.H, src.nz, src.z0, src.H), dst, false, t1, t2);
}

}  // namespace cloudfall::mg
