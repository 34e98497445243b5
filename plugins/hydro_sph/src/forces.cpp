// Pressure, viscous and conductive pair sums (ML91 sec. 2), gathered per particle i:
//   dv_i/dt = -sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) grad_i W_ij                 eq. 2.2
//   du_i/dt = 1/2 sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + Pi_ij) v_ij . grad_i W_ij       eq. 2.7
//           + sum_j m_j (q_i + q_j)(u_i - u_j) r_ij . grad_i W_ij / (rho_ij (r_ij^2 + eta^2))  eq. 2.9
//   Pi_ij = (-alpha mu_ij c_ij + beta mu_ij^2) / rho_ij                                     eq. 2.4
//   mu_ij = h v_ij . r_ij / (r_ij^2 + eta^2) if v_ij . r_ij < 0, else 0, eta^2 = 0.01 h^2    eq. 2.5
//   q_i + q_j = g h (c_ij - 4 mu_ij)                                                        eq. 2.10
// (bars: arithmetic means of i and j). Adaptive mode (grad-h, docs/physics/sph.md §7):
//   dv_i/dt = -sum_j m_j [P_i/(Omega_i rho_i^2) grad W(h_i) + P_j/(Omega_j rho_j^2) grad W(h_j)
//                         + Pi_ij mean(grad W)],   du_i/dt = P_i/(Omega_i rho_i^2) sum_j m_j v_ij . grad W(h_i)
//                         + 1/2 sum_j m_j Pi_ij v_ij . mean(grad W) (+ conduction with mean(grad W)),
//   with h = mean(h_i, h_j) in mu_ij, eta^2 and q.
#include <algorithm>
#include <cmath>

#include <cloudfall/errors.hpp>

#include "solver.hpp"

namespace cloudfall::sph {

void Solver::forces(State& s) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  if (n == 0) return;
  if (cells_.size() != n || rho_.size() != n) throw Error("sph: forces() called before density()");
  for (auto* v : {&vx_, &vy_, &vz_, &P_, &cs_, &u_}) v->resize(n);
  cells_.gather(p.vx.data(), vx_.data());
  cells_.gather(p.vy.data(), vy_.data());
  cells_.gather(p.vz.data(), vz_.data());
  cells_.gather(p.P.data(), P_.data());
  cells_.gather(p.cs.data(), cs_.data());
  cells_.gather(p.u.data(), u_.data());
  mu_max_.resize(n);
  if (settings_.smoothing == Smoothing::Global)
    force_loop<false>(s);
  else
    force_loop<true>(s);
}

template <bool Adaptive>
void Solver::force_loop(State& s) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  const std::uint32_t* order = cells_.order();
  const double *M = m_.data(), *H = h_.data(), *RHO = rho_.data(), *OMEGA = omega_.data();
  const double *VX = vx_.data(), *VY = vy_.data(), *VZ = vz_.data();
  const double *PR = P_.data(), *CS = cs_.data(), *U = u_.data();
  const double alpha = settings_.alpha, beta = settings_.beta, eta2 = settings_.eta2, g = settings_.conduction;
  const CubicSpline& W = kernel_;
  double h_max = 0;
  for (std::size_t k = 0; k < n; ++k) h_max = std::max(h_max, H[k]);

  // P_j / (Omega_j rho_j^2), once per particle.
  std::vector<double>& pr = work_;
  pr.resize(n);
  for (std::size_t k = 0; k < n; ++k) pr[k] = PR[k] / (OMEGA[k] * RHO[k] * RHO[k]);
  const double* PRHO = pr.data();

  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
  prepare_buffers();
#pragma omp parallel
  {
    NeighbourBuffer& nb = buffer();
#pragma omp for schedule(dynamic, 128)
    for (std::ptrdiff_t sk = 0; sk < sn; ++sk) {
      const std::size_t i = static_cast<std::size_t>(sk);
      const double hi = H[i], pri = PRHO[i], ci = CS[i], rhoi = RHO[i], ui = U[i];
      const double vxi = VX[i], vyi = VY[i], vzi = VZ[i];
      // Global: every pair with r < 2h. Adaptive: every pair with r < 2 max(h_i, h_j).
      cells_.collect(i, Adaptive ? 2.0 * std::max(hi, h_max) : 2.0 * hi, nb);
      const std::uint32_t* J = nb.j.data();
      const double *DX = nb.dx.data(), *DY = nb.dy.data(), *DZ = nb.dz.data(), *R2 = nb.r2.data();
      const double inv_hi = 1.0 / hi, gnorm_i = W.norm(hi) * inv_hi * inv_hi;
      const double heta2_i = eta2 * hi * hi;
      double ax = 0, ay = 0, az = 0, dudt = 0, cond = 0, mu_max = 0;
      const std::size_t count = nb.count;
      // One vectorised pass over the neighbour buffer (fixed lane order: deterministic).
#pragma omp simd reduction(+ : ax, ay, az, dudt, cond) reduction(max : mu_max)
      for (std::size_t q = 0; q < count; ++q) {
        const std::uint32_t j = J[q];
        const double dx = DX[q], dy = DY[q], dz = DZ[q], r2 = R2[q];
        const double r = std::sqrt(r2);
        double fi, fj, fbar, h, heta2, inside = 1.0;
        if constexpr (Adaptive) {
          const double hj = H[j], hm = hi > hj ? hi : hj;
          inside = r2 < 4.0 * hm * hm ? 1.0 : 0.0;  // candidates beyond both supports add nothing
          fi = W.gradient_factor(r, hi);  // grad_i W(h_i) = r_ij fi (same rounding as j's fj)
          fj = W.gradient_factor(r, hj);
          fbar = 0.5 * (fi + fj);
          h = 0.5 * (hi + hj);
          heta2 = eta2 * h * h;
        } else {
          fi = fj = fbar = gnorm_i * CubicSpline::df_over_v_flat(r * inv_hi);
          h = hi;
          heta2 = heta2_i;
        }
        const double vdotr = (vxi - VX[j]) * dx + (vyi - VY[j]) * dy + (vzi - VZ[j]) * dz;
        const double inv_d = 1.0 / (r2 + heta2), inv_rhobar = 2.0 / (rhoi + RHO[j]);
        const double mu = vdotr < 0 ? h * vdotr * inv_d : 0.0;  // eq. 2.5
        const double cbar = 0.5 * (ci + CS[j]);
        const double visc = (-alpha * mu * cbar + beta * mu * mu) * inv_rhobar;  // eq. 2.4
        const double mj = M[j];
        double fa, fu;
        if constexpr (Adaptive) {
          fa = pri * fi + PRHO[j] * fj + visc * fbar;
          fu = (pri * fi + 0.5 * visc * fbar) * vdotr;
        } else {
          fa = (pri + PRHO[j] + visc) * fbar;  // eq. 2.2
          fu = 0.5 * fa * vdotr;               // eq. 2.7
        }
        // gradient factors vanish beyond 2h; `inside` removes the rest (adaptive mode)
        ax -= inside * mj * fa * dx;
        ay -= inside * mj * fa * dy;
        az -= inside * mj * fa * dz;
        dudt += inside * mj * fu;
        // eqs. 2.9-2.10, r_ij . grad W = r^2 fbar
        cond += inside * mj * h * (cbar - 4.0 * mu) * (ui - U[j]) * r2 * fbar * inv_rhobar * inv_d;
        const double m_ij = inside > 0 ? -mu : 0.0;
        mu_max = mu_max > m_ij ? mu_max : m_ij;
      }
      const std::size_t o = order[i];
      p.ax[o] += ax;
      p.ay[o] += ay;
      p.az[o] += az;
      p.dudt[o] = dudt + g * cond;
      mu_max_[o] = mu_max;
    }
  }
}

template void Solver::force_loop<false>(State&);
template void Solver::force_loop<true>(State&);

}  // namespace cloudfall::sph
