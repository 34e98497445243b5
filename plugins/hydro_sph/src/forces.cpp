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
  if (sorted_size() != n || rho_.size() != n) throw Error("sph: forces() called before density()");
  for (auto* v : {&vx_, &vy_, &vz_, &P_, &cs_, &u_}) v->resize(n);
  gather_sorted(p.vx.data(), vx_.data());
  gather_sorted(p.vy.data(), vy_.data());
  gather_sorted(p.vz.data(), vz_.data());
  gather_sorted(p.P.data(), P_.data());
  gather_sorted(p.cs.data(), cs_.data());
  gather_sorted(p.u.data(), u_.data());
  mu_max_.resize(n);
  if (settings_.smoothing == Smoothing::Global)
    force_loop<false>(s);
  else
    force_loop<true>(s);
  if (active_of(s).individual && !external_prediction_) record_evaluated(s);
}

// Individual time steps: what each particle's prediction starts from, set at its own evaluations.
void Solver::record_evaluated(const State& s) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  const ActiveSet& act = active_of(s);
  if (rho_last_.size() != n) {
    rho_last_.assign(p.rho.begin(), p.rho.end());
    h_last_.assign(p.h.begin(), p.h.end());
    t_last_.assign(n, s.time());
  }
  const std::size_t count = act.count(ParticleType::Gas, n);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = act.at(ParticleType::Gas, k);
    rho_last_[i] = p.rho[i];
    h_last_[i] = p.h[i];
    t_last_[i] = s.time();
  }
}

// Individual time steps: the inactive particles' density and smoothing length drifted to now with
// the continuity equation, rho(t) = rho_n exp((drho/dt / rho)_n (t - t_n)) and h = h_n (rho_n /
// rho)^(1/d) (the drift of GADGET-2's and SWIFT's individual steps), so that the active particles'
// forces, and the EOS's pressures, see their neighbours at the current time.
void Solver::predict_inactive(State& s) {
  Particles& p = s.particles;
  const ActiveSet& act = active_of(s);
  if (act.all()) return;
  predict_density(p, act.of(ParticleType::Gas).mask, s.time(), {&rho_last_, &h_last_, &t_last_, &drho_dt_});
}

void Solver::predict_density(Particles& p, const std::uint8_t* mask, double t,
                             const std::array<const std::vector<double>*, 4>& last) const {
  const std::size_t n = p.size();
  const std::vector<double> &rho_last = *last[0], &h_last = *last[1], &t_last = *last[2], &drho_dt = *last[3];
  if (rho_last.size() != n || drho_dt.size() != n) return;
  const double d = static_cast<double>(kernel_.dimensions());
  const bool adaptive = settings_.smoothing == Smoothing::Adaptive;
  const auto sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t si = 0; si < sn; ++si) {
    const auto i = static_cast<std::size_t>(si);
    if (mask[i]) continue;
    double x = drho_dt[i] / rho_last[i] * (t - t_last[i]);
    x = std::clamp(x, -0.5, 0.5);  // a factor e^(1/2) at most between two of its evaluations
    p.rho[i] = rho_last[i] * std::exp(x);
    if (adaptive) p.h[i] = h_last[i] * std::exp(-x / d);
  }
}

template <bool Adaptive>
void Solver::force_loop(State& s) {
  Particles& p = s.particles;
  const std::size_t n = p.size();
  const std::uint32_t* order = sorted_order();
  const double *M = m_.data(), *H = h_.data(), *RHO = rho_.data(), *OMEGA = omega_.data();
  const double *VX = vx_.data(), *VY = vy_.data(), *VZ = vz_.data();
  const double *PR = P_.data(), *CS = cs_.data(), *U = u_.data();
  const double alpha = settings_.alpha, beta = settings_.beta, eta2 = settings_.eta2, g = settings_.conduction;
  const CubicSpline& W = kernel_;

  // P_j / (Omega_j rho_j^2), once per particle.
  std::vector<double>& pr = work_;
  pr.resize(n);
  for (std::size_t k = 0; k < n; ++k) pr[k] = PR[k] / (OMEGA[k] * RHO[k] * RHO[k]);
  const double* PRHO = pr.data();
  // Adaptive mode: 1/h_j and sigma/h_j^(d+2), once per particle, so that the pair loop divides only
  // for 1/r (gradient_factor(r, h) = sigma/h^(d+2) f'(v)/v with 1/v = h/r).
  if constexpr (Adaptive) {
    inv_h_.resize(n);
    gnorm_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      inv_h_[k] = 1.0 / H[k];
      gnorm_[k] = W.norm(H[k]) * inv_h_[k] * inv_h_[k];
    }
  }
  const double *INVH = inv_h_.data(), *GN = gnorm_.data();
  // Individual time steps: the active particles only, and the limiter when the core asks for it.
  const ActiveSet& act = active_of(s);
  const bool subset = !act.all(), limiter = act.wake != nullptr;
  const bool track = act.individual;  // each particle's drho/dt, for its prediction while inactive
  if (track) drho_dt_.resize(n);

  // The pair sums of sorted particle i over the neighbours in nb (found by the caller).
  auto particle = [&](std::size_t i, const NeighbourBuffer& nb) {
      const double hi = H[i], pri = PRHO[i], ci = CS[i], rhoi = RHO[i], ui = U[i];
      const double vxi = VX[i], vyi = VY[i], vzi = VZ[i];
      const std::uint32_t* J = nb.j.data();
      const double *DX = nb.dx.data(), *DY = nb.dy.data(), *DZ = nb.dz.data(), *R2 = nb.r2.data();
      const double inv_hi = Adaptive ? INVH[i] : 1.0 / hi;
      const double gnorm_i = Adaptive ? GN[i] : W.norm(hi) * inv_hi * inv_hi;
      const double heta2_i = eta2 * hi * hi;
      double ax = 0, ay = 0, az = 0, dudt = 0, cond = 0, mu_max = 0, drho = 0;
      const std::size_t count = nb.count;
      // One vectorised pass over the neighbour buffer (fixed lane order: deterministic).
#pragma omp simd reduction(+ : ax, ay, az, dudt, cond, drho) reduction(max : mu_max)
      for (std::size_t q = 0; q < count; ++q) {
        const std::uint32_t j = J[q];
        const double dx = DX[q], dy = DY[q], dz = DZ[q], r2 = R2[q];
        const double r = std::sqrt(r2);
        double fi, fj, fbar, h, heta2, inside = 1.0;
        if constexpr (Adaptive) {
          const double hj = H[j], hm = hi > hj ? hi : hj;
          inside = r2 < 4.0 * hm * hm ? 1.0 : 0.0;  // candidates beyond both supports add nothing
          // grad_i W(h_i) = r_ij fi, computed from (r, h_i) alone: bit-identical to j's fj of this
          // pair (pairwise antisymmetry, momentum to round-off).
          const double rinv = 1.0 / r;
          fi = gnorm_i * CubicSpline::df_over_v_flat(r * inv_hi, hi * rinv);
          fj = GN[j] * CubicSpline::df_over_v_flat(r * INVH[j], hj * rinv);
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
        drho += inside * mj * fi * vdotr;  // Omega_i drho_i/dt = sum_j m_j v_ij . grad_i W(h_i)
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
      if (track) drho_dt_[o] = drho / OMEGA[i];
      if (limiter) {  // every neighbour j of the pair sums: wake[j] >= bin(i) - limiter_levels
        for (std::size_t q = 0; q < count; ++q) {
          if constexpr (Adaptive) {
            const double hj = H[J[q]], hm = hi > hj ? hi : hj;
            if (!(R2[q] < 4.0 * hm * hm)) continue;
          }
          act.raise_wake(o, order[J[q]]);
        }
      }
  };

  prepare_buffers();
  if constexpr (Adaptive) {
    // Every pair with r < 2 max(h_i, h_j): the scatter-gather candidate list of i's leaf (its own 2 h
    // and every node whose 2 h_max reaches it), then collect() keeps r < max(2 h_i, 2 h_j) exactly.
    const std::vector<Tree::index_t> groups = tree_.groups(kTreeGroupSize);
    const std::uint8_t* mask = subset ? act.of(ParticleType::Gas).mask : nullptr;
    if (subset) select_active(act, &groups);
    const std::vector<Tree::index_t>& leaves = subset ? active_groups_ : groups;
    const std::ptrdiff_t nleaves = static_cast<std::ptrdiff_t>(leaves.size());
#pragma omp parallel
    {
      NeighbourBuffer& nb = buffer();
      TreeCandidates& cand = candidates();
#pragma omp for schedule(dynamic, 8)
      for (std::ptrdiff_t l = 0; l < nleaves; ++l) {
        const TreeNode& leaf = tree_.node(leaves[static_cast<std::size_t>(l)]);
        double h_leaf = 0;
        for (std::size_t k = leaf.first; k < leaf.first + leaf.count; ++k) h_leaf = std::max(h_leaf, H[k]);
        tree_.group_candidates(leaves[static_cast<std::size_t>(l)], 2.0 * h_leaf, true, cand);
        for (std::size_t k = leaf.first; k < leaf.first + leaf.count; ++k) {
          if (mask && !mask[order[k]]) continue;
          tree_.collect(cand, tree_.xs()[k], tree_.ys()[k], tree_.zs()[k], 2.0 * H[k], nb);
          particle(k, nb);
        }
      }
    }
  } else {
    if (subset) select_active(act, nullptr);
    const std::uint32_t* list = subset ? active_points_.data() : nullptr;  // every point, or the active
    const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(subset ? active_points_.size() : n);
#pragma omp parallel
    {
      NeighbourBuffer& nb = buffer();
#pragma omp for schedule(dynamic, 128)
      for (std::ptrdiff_t sk = 0; sk < sn; ++sk) {
        const std::size_t i = list ? list[sk] : static_cast<std::size_t>(sk);
        cells_.collect(i, 2.0 * H[i], nb);  // every pair with r < 2h
        particle(i, nb);
      }
    }
  }
}

template void Solver::force_loop<false>(State&);
template void Solver::force_loop<true>(State&);

}  // namespace cloudfall::sph
