// Tests of the Maclaurin disk (ML91 eqs. 8.2-8.4): count, mass, centre of mass, the mass profile
// M(<r) = 1 − (1 − r²)^(3/2) for both methods (Kolmogorov–Smirnov bound), rotation, reproducibility.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "maclaurin_disk_ic.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::plugins::MaclaurinDiskIC;

namespace {

Particles generate(std::initializer_list<std::pair<std::string, ParamValue>> given) {
  return testing::generate_ic<MaclaurinDiskIC>(given);
}
using testing::ks_bound;
using testing::ks_distance;

double maclaurin_mass(double r) { return r >= 1 ? 1.0 : 1.0 - std::pow(1.0 - r * r, 1.5); }

}  // namespace

TEST_CASE("maclaurin disk: count - mass 1 - centre of mass at the origin - in the plane", "[ic_maclaurin_disk]") {
  for (const std::string method : {"radial_map", "rejection"}) {
    const Particles p = generate({{"method", method}, {"particles", 4000LL}});
    INFO(method);
    REQUIRE(p.size() == 4000);
    double mass = 0, rmax = 0;
    Vec3 com = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      mass += p.m[i];
      com += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
      rmax = std::max(rmax, std::hypot(p.x[i], p.y[i]));
      REQUIRE(p.z[i] == 0.0);
    }
    CHECK(std::abs(mass - 1.0) < 2.3e-16 * p.size());
    CHECK(com.norm() < 1e-15);
    CHECK(rmax < 1.05);  // inside R before the shift of ~ R/sqrt(N)
  }
}

TEST_CASE("maclaurin disk: M(<r) = 1 - (1 - r^2)^(3/2) and uniform azimuth - both methods", "[ic_maclaurin_disk]") {
  for (const std::string method : {"radial_map", "rejection"}) {
    for (long long seed : {1LL, 5LL, 2024LL}) {
      for (long long n : {1000LL, 4000LL, 32000LL}) {
        const Particles p = generate({{"method", method}, {"seed", seed}, {"particles", n}});
        std::vector<double> r(p.size()), phi(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) {
          r[i] = std::hypot(p.x[i], p.y[i]);
          phi[i] = std::atan2(p.y[i], p.x[i]);
        }
        const double d_r = ks_distance(r, maclaurin_mass);
        const double d_phi = ks_distance(phi, [](double x) { return (x + constants::pi) / (2 * constants::pi); });
        INFO(method << ", seed " << seed << ", N " << n << ": KS r " << d_r << ", phi " << d_phi << ", bound "
                    << ks_bound(n));
        CHECK(d_r < ks_bound(n));
        CHECK(d_phi < ks_bound(n));
        // A uniform disk (M = r²) differs from the Maclaurin profile by up to 0.148 (at r² = 5/9): from
        // N = 4000 on that is beyond 3 bounds, so the test tells the profiles apart.
        if (n >= 4000) CHECK(ks_distance(r, [](double x) { return std::min(1.0, x * x); }) > 3 * ks_bound(n));
      }
    }
  }
}

TEST_CASE("maclaurin disk: reproducible per seed and the two methods give different fields", "[ic_maclaurin_disk]") {
  const Particles a = generate({{"seed", 9LL}, {"particles", 3000LL}});
  const Particles b = generate({{"seed", 9LL}, {"particles", 3000LL}});
  const Particles c = generate({{"seed", 10LL}, {"particles", 3000LL}});
  const Particles d = generate({{"seed", 9LL}, {"particles", 3000LL}, {"method", std::string("rejection")}});
  const Particles e = generate({{"seed", 9LL}, {"particles", 3000LL}, {"method", std::string("rejection")}});
  CHECK(a.x == b.x);
  CHECK(a.y == b.y);
  CHECK(a.vx == b.vx);
  CHECK(d.x == e.x);
  CHECK(a.x != c.x);
  CHECK(a.x != d.x);
}

TEST_CASE("maclaurin disk: rotation modes", "[ic_maclaurin_disk]") {
  // Equilibrium: the disk's in-plane gravity is Ω² r with Ω² = 3πGM/(4R³): Ω = 1.535 in code units.
  CHECK(MaclaurinDiskIC::equilibrium_omega(1.0, 1.0) == Approx(1.5350).epsilon(1e-4));
  const Particles p = generate({{"particles", 1000LL}, {"temperature", 70.0}});
  const double om = std::sqrt(3.0 * constants::pi / 4.0);
  for (std::size_t i = 0; i < p.size(); i += 13) {
    CHECK(p.vx[i] == Approx(-om * p.y[i]).margin(1e-15));
    CHECK(p.vy[i] == Approx(om * p.x[i]).margin(1e-15));
    CHECK(p.vz[i] == 0.0);
    CHECK(p.T[i] == 70.0);
  }
  const Particles still = generate({{"particles", 100LL}, {"rotation", std::string("none")}});
  CHECK(*std::max_element(still.vx.begin(), still.vx.end()) == 0.0);
  const Particles given = generate({{"particles", 100LL}, {"rotation", std::string("given")}, {"omega", 0.7}});
  CHECK(given.vy[3] == Approx(0.7 * given.x[3]).margin(1e-15));
  CHECK_THROWS_AS(generate({{"rotation", std::string("given")}}), ConfigError);
  CHECK_THROWS_AS(generate({{"omega", 0.7}}), ConfigError);  // rotation defaults to equilibrium
}
