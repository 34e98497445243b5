// Time-step limit (Monaghan 1989; docs/physics/sph.md §8):
//   dt = min_i min( C_cour h_i / (c_i + 1.2 (alpha c_i + beta max_j |mu_ij|)),  C_force (h_i/|a_i|)^(1/2) )
// max_j |mu_ij| is that of the last forces(); a_i is the total acceleration (hydro and gravity).
#include <algorithm>
#include <cmath>
#include <limits>

#include "solver.hpp"

namespace cloudfall::sph {

double Solver::particle_dt(const Particles& p, std::size_t i, bool have_mu) const {
  const double alpha = settings_.alpha, beta = settings_.beta;
  const double cc = settings_.courant, cf = settings_.force_factor;
  double dt = std::numeric_limits<double>::infinity();
  const double h = p.h[i], c = p.cs[i];
  const double mu = have_mu ? mu_max_[i] : 0.0;
  const double signal = c + 1.2 * (alpha * c + beta * mu);
  if (signal > 0) dt = std::min(dt, cc * h / signal);
  const double a = std::sqrt(p.ax[i] * p.ax[i] + p.ay[i] * p.ay[i] + p.az[i] * p.az[i]);
  if (a > 0) dt = std::min(dt, cf * std::sqrt(h / a));
  return dt;
}

// The minimum over particles of particle_dt (min is exact: the same bits as the per-particle limits).
double Solver::dt_limit(const State& s) const {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  const bool have_mu = mu_max_.size() == n;
  double dt = std::numeric_limits<double>::infinity();
  const std::ptrdiff_t sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for reduction(min : dt) schedule(static)
  for (std::ptrdiff_t si = 0; si < sn; ++si) dt = std::min(dt, particle_dt(p, static_cast<std::size_t>(si), have_mu));
  return dt;
}

void Solver::dt_limits(const State& s, double* limit) const {
  const Particles& p = s.particles;
  const ActiveSet& a = s.active();
  const bool have_mu = mu_max_.size() == p.size();
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(a.count(ParticleType::Gas, p.size()));
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < count; ++k) {
    const std::size_t i = a.at(ParticleType::Gas, static_cast<std::size_t>(k));
    const double dt = particle_dt(p, i, have_mu);
    if (dt < limit[i]) limit[i] = dt;
  }
}

}  // namespace cloudfall::sph
