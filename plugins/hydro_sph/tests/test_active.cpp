// Individual time steps (sdk active_set.hpp): density and forces for an active subset reproduce the
// full evaluation for the active particles and leave the others alone; the limiter's wake array;
// the per-particle time-step limits. Both smoothing modes, on a centrally condensed random cloud.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cloudfall_core/state_control.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "sph_fixtures.hpp"

using namespace cloudfall;
using namespace cloudfall::sph;

namespace {

constexpr double kGamma = 5.0 / 3.0;

// Active particles: each with probability `fraction` (scattered: most tree leaves and cells hold
// active and inactive particles), or those with x in the lowest `fraction` (a clustered region, as
// the dense part of a cloud on short steps: a boundary layer of its neighbours, the rest far away).
std::vector<std::uint8_t> scattered(std::size_t n, double fraction, unsigned seed) {
  std::vector<std::uint8_t> mask(n, 0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (auto& m : mask) m = U(rng) < fraction ? 1 : 0;
  return mask;
}
std::vector<std::uint8_t> clustered(const Particles& p, double fraction) {
  std::vector<double> x = p.x;
  const auto at = x.begin() + static_cast<std::ptrdiff_t>(fraction * static_cast<double>(x.size()));
  std::nth_element(x.begin(), at, x.end());
  std::vector<std::uint8_t> mask(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) mask[i] = p.x[i] < *at ? 1 : 0;
  return mask;
}

// An ActiveSet over the gas with its own storage: the active ones in bin 6, the others in bin 0;
// wake at -128.
struct Active {
  std::vector<std::uint32_t> index;
  std::vector<std::uint8_t> mask;
  std::vector<std::int8_t> bin, wake;
  std::vector<double> dt;
  ActiveSet set;

  explicit Active(std::vector<std::uint8_t> m)
      : mask(std::move(m)), bin(mask.size(), 0), wake(mask.size(), -128), dt(mask.size(), 1.0) {
    for (std::size_t i = 0; i < mask.size(); ++i) {
      if (mask[i]) {
        index.push_back(static_cast<std::uint32_t>(i));
        bin[i] = 6;
        dt[i] = 1.0 / 64;
      }
    }
    set.individual = true;
    set.everyone = false;
    ActiveSet::Type& gas = set.type[0];
    gas.index = index.data();
    gas.count = index.size();
    gas.mask = mask.data();
    gas.bin = bin.data();
    gas.dt = dt.data();
    set.wake = wake.data();
  }
  Active(const Active&) = delete;  // set points into this object's vectors
  Active& operator=(const Active&) = delete;
};

// What an evaluation writes, per particle.
struct Fields {
  std::vector<double> v[8];
  explicit Fields(const Particles& p) {
    const std::vector<double>* f[8] = {&p.rho, &p.h, &p.ax, &p.ay, &p.az, &p.dudt, &p.P, &p.cs};
    for (int k = 0; k < 8; ++k) v[k] = *f[k];
  }
};
const char* const kFieldNames[8] = {"rho", "h", "ax", "ay", "az", "dudt", "P", "cs"};

// The ideal-gas EOS for the active particles (all of them with global steps), as an EOS module would.
void pressure(State& s) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();
  for (std::size_t k = 0; k < a.count(ParticleType::Gas, p.size()); ++k) {
    const std::size_t i = a.at(ParticleType::Gas, k);
    p.P[i] = (kGamma - 1.0) * p.rho[i] * p.u[i];
    p.cs[i] = std::sqrt(kGamma * (kGamma - 1.0) * p.u[i]);
  }
}

// One evaluation as the core runs it: a and dudt of the active particles zeroed, density, EOS, forces.
void evaluate(Solver& solver, State& s) {
  Particles& p = s.particles;
  const ActiveSet& a = s.active();
  for (std::size_t k = 0; k < a.count(ParticleType::Gas, p.size()); ++k) {
    const std::size_t i = a.at(ParticleType::Gas, k);
    p.ax[i] = p.ay[i] = p.az[i] = p.dudt[i] = 0;
  }
  solver.density(s);
  pressure(s);
  solver.forces(s);
}

// Further full evaluations at fixed positions until one reproduces the last bit for bit (the h
// iteration and the global mode's cells start from the last h, so the first ones still move by
// round-off).
void settle(Solver& solver, State& s) {
  for (int round = 0; round < 6; ++round) {
    const Fields before(s.particles);
    evaluate(solver, s);
    const Fields after(s.particles);
    bool same = true;
    for (int k = 0; k < 8; ++k) same = same && before.v[k] == after.v[k];
    if (same) return;
  }
  FAIL("the full evaluation did not reach a fixed point at unchanged positions");
}

const char* name(Smoothing mode) { return mode == Smoothing::Global ? "global" : "adaptive"; }

// A centrally condensed random cloud (rho ~ 1/r^1.5: h varies ~5x) after one full evaluation.
struct Evaluated {
  State s;
  Solver solver;
  explicit Evaluated(Smoothing mode) : solver(test::make_settings(mode, 50)) {
    test::random_cloud(s, 4000, 1.0, 13);
    evaluate(solver, s);
  }
};

}  // namespace

TEST_CASE("active set: the active particles get the full evaluation's values, the others keep theirs",
          "[sph][active]") {
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    INFO("smoothing " << name(mode));
    Evaluated c(mode);
    auto& [s, solver] = c;
    settle(solver, s);
    const Fields full(s.particles);  // the full evaluation (its own fixed point)
    const std::vector<double> mu_full = solver.last_mu_max();

    for (bool cluster : {false, true}) {
      INFO((cluster ? "clustered" : "scattered") << " active set");
      Active act(cluster ? clustered(s.particles, 0.2) : scattered(s.particles.size(), 0.2, 5));
      REQUIRE(act.index.size() > 600);
      core::StateControl::set_active(s, act.set);
      evaluate(solver, s);
      const Fields now(s.particles);
      const Particles& p = s.particles;
      // Bit-identical, not merely close: an active particle's sums see the same neighbours (the cell
      // list or tree over every particle at the same positions, with the same h), in the same order,
      // with the same neighbour values (the inactive ones' stored h, rho, P, cs and Omega are those
      // of the full evaluation, which is its own fixed point).
      for (int k = 0; k < 8; ++k) {
        INFO(kFieldNames[k]);
        std::size_t differ = 0;
        for (std::size_t i = 0; i < p.size(); ++i) differ += now.v[k][i] != full.v[k][i] ? 1 : 0;
        CHECK(differ == 0);
      }
      CHECK(solver.last_mu_max() == mu_full);

      // Inactive particles are not written at all: poison them and evaluate again.
      const double nan = std::numeric_limits<double>::quiet_NaN();
      std::vector<double>* poisoned[] = {&s.particles.ax, &s.particles.ay, &s.particles.az, &s.particles.dudt};
      for (std::size_t i = 0; i < p.size(); ++i)
        if (!act.mask[i])
          for (auto* v : poisoned) (*v)[i] = nan;
      evaluate(solver, s);
      std::size_t written = 0, wrong = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (act.mask[i]) {
          wrong += p.ax[i] != full.v[2][i] || p.dudt[i] != full.v[5][i] || p.rho[i] != full.v[0][i] ? 1 : 0;
        } else {
          for (auto* v : poisoned) written += std::isnan((*v)[i]) ? 0 : 1;
        }
      }
      CHECK(written == 0);
      CHECK(wrong == 0);
      for (std::size_t i = 0; i < p.size(); ++i)  // undo the poison for the next active set
        if (!act.mask[i])
          for (int k = 0; k < 4; ++k) (*poisoned[k])[i] = full.v[2 + k][i];
    }
  }
}

TEST_CASE("active set: an active particle's values do not depend on the thread count", "[sph][active][threads]") {
  const int threads_before = omp_get_max_threads();
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    std::vector<Fields> ref;  // the 1-thread run's
    std::vector<std::int8_t> wake_ref;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      Evaluated c(mode);
      auto& [s, solver] = c;
      Particles& p = s.particles;
      const std::size_t n = p.size();
      std::vector<double> omega(n);  // each particle's Omega (1 in global mode)
      std::vector<std::uint32_t> order_before(solver.sorted_order(), solver.sorted_order() + n);
      for (std::size_t k = 0; k < n; ++k) omega[order_before[k]] = solver.sorted_omega()[k];
      // Move everyone, so that the active evaluation computes new values in a new sorted order.
      for (std::size_t i = 0; i < n; ++i) p.x[i] += 0.3 * p.h[i] * std::sin(7.0 * p.y[i] + 1.0);
      Active act(scattered(n, 0.2, 9));
      core::StateControl::set_active(s, act.set);
      evaluate(solver, s);
      // An inactive neighbour's Omega, which forces() reads, is that of its own last evaluation.
      std::size_t moved = 0, kept = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = solver.sorted_order()[k];
        moved += i != order_before[k] ? 1 : 0;
        if (!act.mask[i]) kept += solver.sorted_omega()[k] == omega[i] ? 1 : 0;
      }
      CHECK(moved > n / 10);
      CHECK(kept == n - act.index.size());
      if (ref.empty()) {
        ref.emplace_back(p);
        wake_ref = act.wake;
      } else {
        const Fields now(p);
        for (int k = 0; k < 8; ++k) REQUIRE(now.v[k] == ref[0].v[k]);
        REQUIRE(act.wake == wake_ref);
      }
    }
  }
  omp_set_num_threads(threads_before);
}

TEST_CASE("active set: the limiter wakes exactly the neighbours of active particles", "[sph][active][limiter]") {
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    INFO("smoothing " << name(mode));
    Evaluated c(mode);
    auto& [s, solver] = c;
    const Particles& p = s.particles;
    Active act(clustered(p, 0.2));
    core::StateControl::set_active(s, act.set);
    evaluate(solver, s);
    // By brute force: j is a neighbour of active i when r_ij < 2 h_i (global mode) or
    // r_ij < 2 max(h_i, h_j) (adaptive: the pair sums' support), h as in the forces.
    std::vector<char> neighbour(p.size(), 0);
    for (std::uint32_t i : act.index) {
      for (std::size_t j = 0; j < p.size(); ++j) {
        const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
        const double hm = mode == Smoothing::Global ? p.h[i] : std::max(p.h[i], p.h[j]);
        if (dx * dx + dy * dy + dz * dz < 4.0 * hm * hm) neighbour[j] = 1;
      }
    }
    std::size_t woken = 0, wrong = 0, untouched = 0;
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (neighbour[j]) {
        ++woken;
        wrong += act.wake[j] == 6 - act.set.limiter_levels ? 0 : 1;  // bin 6 - 2 levels: 4
      } else {
        ++untouched;
        wrong += act.wake[j] == -128 ? 0 : 1;
      }
    }
    INFO(woken << " neighbours of active particles, " << untouched << " others");
    CHECK(wrong == 0);
    CHECK(woken > act.index.size());  // the active ones and a layer around them...
    CHECK(untouched > p.size() / 2);  // ...not everyone
  }
}

TEST_CASE("active set: per-particle time-step limits", "[sph][active][timestep]") {
  for (Smoothing mode : {Smoothing::Global, Smoothing::Adaptive}) {
    INFO("smoothing " << name(mode));
    Evaluated c(mode);
    auto& [s, solver] = c;
    const std::size_t n = s.particles.size();
    const double inf = std::numeric_limits<double>::infinity();
    // Everyone active (global steps): the minimum over the particles is dt_limit.
    std::vector<double> limit(n, inf);
    solver.dt_limits(s, limit.data());
    double lowest = inf;
    for (double d : limit) {
      REQUIRE(d < inf);
      lowest = std::min(lowest, d);
    }
    CHECK(lowest == solver.dt_limit(s));
    // Entries are lowered, never raised.
    std::vector<double> capped(n, 0.5 * lowest);
    solver.dt_limits(s, capped.data());
    for (double d : capped) REQUIRE(d == 0.5 * lowest);
    // An active subset: its entries are the same per-particle limits, the others untouched.
    Active act(scattered(n, 0.2, 3));
    core::StateControl::set_active(s, act.set);
    std::vector<double> some(n, inf);
    solver.dt_limits(s, some.data());
    for (std::size_t i = 0; i < n; ++i) REQUIRE(some[i] == (act.mask[i] ? limit[i] : inf));
  }
}
