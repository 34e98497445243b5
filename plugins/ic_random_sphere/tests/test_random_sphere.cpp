// Tests of the random sphere (ML91 eq. 8.1): count, mass, centre of mass, radial and angular
// distributions (Kolmogorov–Smirnov bounds), reproducibility.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <cloudfall/ic_helpers.hpp>
#include "random_sphere_ic.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::plugins::RandomSphereIC;

namespace {

Particles generate(std::initializer_list<std::pair<std::string, ParamValue>> given) {
  return testing::generate_ic<RandomSphereIC>(given);
}
using testing::ks_bound;
using testing::ks_distance;

}  // namespace

TEST_CASE("portable uniform deviates: the standard mt19937_64 sequence - mapped into the open unit interval", "[ic_random_sphere]") {
  std::mt19937_64 gen;  // default seed 5489: the C++ standard fixes its 10000th output
  for (int i = 0; i < 9999; ++i) gen();
  const double q = ic::uniform_open01(gen);
  CHECK(q == (static_cast<double>(9981545732273789042ULL >> 11) + 0.5) * 0x1.0p-53);
  std::mt19937_64 g2(3);
  double lo = 1, hi = 0;
  for (int i = 0; i < 100000; ++i) {
    const double x = ic::uniform_open01(g2);
    lo = std::min(lo, x), hi = std::max(hi, x);
  }
  CHECK(lo > 0.0);
  CHECK(hi < 1.0);
  CHECK(ic::uniform_open01(g2) != ic::uniform_open01(g2));
}

TEST_CASE("random sphere: count - mass 1 - centre of mass at the origin - inside R", "[ic_random_sphere]") {
  for (long long seed : {1LL, 2LL, 99LL}) {
    const Particles p = generate({{"seed", seed}});
    REQUIRE(p.size() == 6912);
    double mass = 0;
    Vec3 com = Vec3::Zero();
    double rmax = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      mass += p.m[i];
      com += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
      rmax = std::max(rmax, std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]));
    }
    CHECK(std::abs(mass - 1.0) < 2.3e-16 * p.size());  // naive sum of N equal terms
    CHECK(com.norm() < 1e-15);
    // Inside R before the shift; the shift is ~ R/sqrt(N) ~ 0.012 at most a few times that.
    CHECK(rmax < 1.05);
    CHECK(rmax > 0.98);
  }
}

TEST_CASE("random sphere: M(<r) = r^3 and isotropy within Kolmogorov-Smirnov bounds", "[ic_random_sphere]") {
  for (long long seed : {1LL, 7LL, 12345LL}) {
    for (long long n : {1000LL, 6912LL, 40000LL}) {
      const Particles p = generate({{"seed", seed}, {"particles", n}});
      std::vector<double> r(p.size()), mu(p.size()), phi(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        r[i] = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
        mu[i] = p.z[i] / r[i];
        phi[i] = std::atan2(p.y[i], p.x[i]);
      }
      INFO("seed " << seed << ", N " << n);
      // The centre-of-mass shift (~ R/sqrt(N)) moves each radius by δ cos α, changing the empirical
      // M(<r) only at second order, O(1/N), well inside the bound.
      const double d_r = ks_distance(r, [](double x) { return std::min(1.0, x * x * x); });
      const double d_mu = ks_distance(mu, [](double x) { return 0.5 * (x + 1.0); });
      const double d_phi = ks_distance(phi, [](double x) { return (x + constants::pi) / (2 * constants::pi); });
      INFO("KS distances r " << d_r << ", cos theta " << d_mu << ", phi " << d_phi << ", bound " << ks_bound(n));
      CHECK(d_r < ks_bound(n));
      CHECK(d_mu < ks_bound(n));
      CHECK(d_phi < ks_bound(n));
    }
  }
}

TEST_CASE("random sphere: the same seed gives the same particles and another seed different ones", "[ic_random_sphere]") {
  const Particles a = generate({{"seed", 42LL}});
  const Particles b = generate({{"seed", 42LL}});
  const Particles c = generate({{"seed", 43LL}});
  CHECK(a.x == b.x);  // bitwise
  CHECK(a.y == b.y);
  CHECK(a.z == b.z);
  CHECK(a.vx == b.vx);
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) same += a.x[i] == c.x[i];
  CHECK(same == 0);
}

TEST_CASE("random sphere: rotation - temperature - errors", "[ic_random_sphere]") {
  const Particles p = generate({{"omega", 0.3}, {"temperature", 65.0}, {"particles", 500LL}});
  Vec3 mom = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.vx[i] == Approx(-0.3 * p.y[i]).margin(1e-15));
    CHECK(p.vy[i] == Approx(0.3 * p.x[i]).margin(1e-15));
    CHECK(p.T[i] == 65.0);
    mom += p.m[i] * Vec3(p.vx[i], p.vy[i], p.vz[i]);
  }
  CHECK(mom.norm() < 1e-16);  // rotation about the centre of mass: no net momentum
  CHECK_THROWS_AS(generate({{"omega", 0.3}, {"v_equator", 1.7}}), ConfigError);
}

TEST_CASE("random sphere: the inverse_r profile has M(<r) = r^2 within Kolmogorov-Smirnov bounds", "[ic_random_sphere]") {
  for (long long seed : {1LL, 7LL, 12345LL}) {
    for (long long n : {1000LL, 10000LL, 40000LL}) {
      const Particles p = generate({{"seed", seed}, {"particles", n}, {"profile", std::string("inverse_r")}});
      REQUIRE(p.size() == static_cast<std::size_t>(n));
      std::vector<double> r(p.size()), mu(p.size()), phi(p.size());
      double mass = 0;
      Vec3 com = Vec3::Zero();
      for (std::size_t i = 0; i < p.size(); ++i) {
        r[i] = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]);
        mu[i] = p.z[i] / r[i];
        phi[i] = std::atan2(p.y[i], p.x[i]);
        mass += p.m[i];
        com += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
      }
      INFO("seed " << seed << ", N " << n);
      CHECK(std::abs(mass - 1.0) < 2.3e-16 * p.size());
      CHECK(com.norm() < 1e-15);
      // M(<r) = r^2 (rho = 1/(2 pi r)): the empirical M(<r) of N independent radii differs from it by the KS
      // distance, below 1.95/sqrt(N) but once in a thousand samples (0.0195 at N = 1e4). The centre-of-mass
      // shift δ ~ R/sqrt(N) changes the empirical M(<r) only at second order, ~ δ² M''(r) = O(1/N).
      const double d_r = ks_distance(r, [](double x) { return std::min(1.0, x * x); });
      const double d_mu = ks_distance(mu, [](double x) { return 0.5 * (x + 1.0); });
      const double d_phi = ks_distance(phi, [](double x) { return (x + constants::pi) / (2 * constants::pi); });
      INFO("KS distances r " << d_r << ", cos theta " << d_mu << ", phi " << d_phi << ", bound " << ks_bound(n));
      CHECK(d_r < ks_bound(n));
      CHECK(d_mu < ks_bound(n));
      CHECK(d_phi < ks_bound(n));
      // The same deviates as the uniform sphere, only the radial map differs: r_inverse = r_uniform^{3/2}.
      if (n == 1000) {
        const auto pu = RandomSphereIC::positions(static_cast<std::size_t>(n), static_cast<std::uint64_t>(seed), 1.0);
        const auto pr = RandomSphereIC::positions(static_cast<std::size_t>(n), static_cast<std::uint64_t>(seed), 1.0,
                                                  RandomSphereIC::Profile::InverseR);
        for (std::size_t i = 0; i < pu.size(); ++i) CHECK(pr[i].norm() == Approx(std::pow(pu[i].norm(), 1.5)).epsilon(1e-13));
      }
    }
  }
}

TEST_CASE("random sphere: internal_energy sets u instead of T - not both", "[ic_random_sphere]") {
  const Particles p = generate({{"particles", 300LL}, {"internal_energy", 0.05}, {"profile", std::string("inverse_r")}});
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.u[i] == 0.05);
    CHECK(std::isnan(p.T[i]));  // the EOS reports T from u
  }
  const Particles t = generate({{"particles", 300LL}});
  CHECK(std::isnan(t.u[0]));
  CHECK(t.T[0] == 10.0);
  CHECK_THROWS_AS(generate({{"internal_energy", 0.05}, {"temperature", 30.0}}), ConfigError);
}
