// Tests of the bcc-lattice sphere: count, mass, centre of mass, radial profile, rotation, errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sphere_ic.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::plugins::SphereIC;

namespace {

struct CapturingLog final : Log {
  std::vector<std::string> lines;
  void info(const std::string& m) override { lines.push_back(m); }
  void warn(const std::string& m) override { lines.push_back("warning: " + m); }
};

struct Generated {
  State state;
  CapturingLog log;
};

void generate(Generated& g, std::initializer_list<std::pair<std::string, ParamValue>> given) {
  g.state.units = UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec);
  g.state.log = &g.log;
  SphereIC ic(testing::resolve_params(SphereIC::describe(), given), RunContext{});
  ParticleBuilder b(g.state.particles);
  ic.generate(b, g.state);
}

double radius_of(const Particles& p, std::size_t i) { return std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i] + p.z[i] * p.z[i]); }

}  // namespace

TEST_CASE("sphere: the paper's request gives the nearest attainable count and reports it", "[ic_sphere]") {
  Generated g;
  generate(g, {});
  // With a lattice point at the centre the shells around N = 12912 end at 12891 and 12939 (README).
  CHECK(g.state.particles.size() == 12891);
  REQUIRE(!g.log.lines.empty());
  CHECK(g.log.lines.back().find("12891 particles (requested 12912)") != std::string::npos);
}

TEST_CASE("sphere: the offset lattice reproduces the paper's 12912 exactly", "[ic_sphere]") {
  Generated g;
  generate(g, {{"lattice_offset", Vec3(0.375, 0.25, 0.0)}});
  CHECK(g.state.particles.size() == 12912);
}

TEST_CASE("sphere: count close to the request - mass 1 - centre of mass at the origin", "[ic_sphere]") {
  for (long long n : {500LL, 4000LL, 12912LL, 30000LL}) {
    for (const Vec3& off : {Vec3(0, 0, 0), Vec3(0.375, 0.25, 0.0), Vec3(0.1, 0.2, 0.3)}) {
      Generated g;
      generate(g, {{"particles", n}, {"lattice_offset", off}});
      const Particles& p = g.state.particles;
      INFO("requested " << n << ", offset " << off.transpose() << ", got " << p.size());
      // The count is the nearest shell boundary. An orbit of the cubic group holds up to 48 points and
      // several orbits can share a radius (i² + j² + k² with many representations), so the gaps grow
      // slowly with N: measured up to 61 at N = 30000. Half a percent plus 48 bounds them here.
      CHECK(std::abs(static_cast<double>(p.size()) - n) <= 48 + 0.005 * n);
      double mass = 0;
      Vec3 com = Vec3::Zero();
      for (std::size_t i = 0; i < p.size(); ++i) {
        mass += p.m[i];
        com += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
      }
      // Naive summation of N equal terms: error below N ulp.
      CHECK(std::abs(mass - 1.0) < 2.3e-16 * p.size());
      CHECK(com.norm() < 1e-14);
      CHECK(std::equal(p.m.begin() + 1, p.m.end(), p.m.begin()));  // equal masses
    }
  }
}

TEST_CASE("sphere: radial mass profile M(<r) = r^3 to lattice discreteness", "[ic_sphere]") {
  Generated g;
  generate(g, {});
  const Particles& p = g.state.particles;
  std::vector<double> r(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) r[i] = radius_of(p, i);
  std::sort(r.begin(), r.end());
  CHECK(r.back() <= 1.0);
  const double a = std::cbrt(2.0 * 4.0 * constants::pi / 3.0 / p.size());  // the lattice spacing
  CHECK(r.back() > 1.0 - a);
  // M(<r) counts whole shells, so it steps by up to 48/N around the continuum r³; the lattice-point count
  // of a ball deviates from its volume by a surface term of order (area × a/4) × density, i.e.
  // |ΔM| ≲ 3 r² (a/4) / R³ (Gauss circle problem; it is much smaller on average). a = 0.087 here.
  double worst = 0;
  for (double x = 0.1; x <= 1.0 + 1e-12; x += 0.05) {
    const double m = static_cast<double>(std::lower_bound(r.begin(), r.end(), x) - r.begin()) / p.size();
    const double bound = 3.0 * x * x * a / 4.0 + 48.0 / p.size();
    INFO("r = " << x << ": M(<r) = " << m << " against " << x * x * x);
    CHECK(std::abs(m - x * x * x) < bound);
    worst = std::max(worst, std::abs(m - x * x * x) / bound);
  }
  INFO("worst |M - r^3| / bound = " << worst);
  CHECK(worst < 1.0);
}

TEST_CASE("sphere: solid-body rotation from omega or v_equator", "[ic_sphere]") {
  Generated g;
  generate(g, {{"particles", 2000LL}, {"omega", 0.5}});
  const Particles& p = g.state.particles;
  for (std::size_t i = 0; i < p.size(); i += 37) {
    CHECK(p.vx[i] == Approx(-0.5 * p.y[i]).margin(1e-15));
    CHECK(p.vy[i] == Approx(0.5 * p.x[i]).margin(1e-15));
    CHECK(p.vz[i] == 0.0);
  }
  Generated ge;
  generate(ge, {{"particles", 2000LL}, {"v_equator", 2.2}});
  // Ω = v_e / R in code units: 2.2 km/s over (G M/R)^½ = 1.86 km/s for M = 1e4 Msun, R = 12.6 pc.
  const double omega = 2.2 * constants::km / ge.state.units.velocity_cm_s;
  CHECK(omega == Approx(1.18).epsilon(0.01));
  CHECK(ge.state.particles.vy[5] == Approx(omega * ge.state.particles.x[5]).margin(1e-15));
  CHECK(ge.state.particles.T[5] == 10.0);
}

TEST_CASE("sphere: given spacing - bad combinations are configuration errors", "[ic_sphere]") {
  Generated g;
  generate(g, {{"spacing", 0.25}});
  // The lattice points within 4 lattice units of a lattice point (counted independently).
  std::size_t expect = 0;
  for (int s = 0; s < 2; ++s)
    for (int i = -5; i <= 5; ++i)
      for (int j = -5; j <= 5; ++j)
        for (int k = -5; k <= 5; ++k) {
          const double x = i + 0.5 * s, y = j + 0.5 * s, z = k + 0.5 * s;
          expect += x * x + y * y + z * z <= 16.0;
        }
  CHECK(g.state.particles.size() == expect);
  Generated bad;
  CHECK_THROWS_AS(generate(bad, {{"spacing", 0.25}, {"particles", 100LL}}), ConfigError);
  CHECK_THROWS_AS(generate(bad, {{"lattice_offset", Vec3(0, 1.0, 0)}}), ConfigError);
  CHECK_THROWS_AS(generate(bad, {{"omega", 1.0}, {"v_equator", 1.0}}), ConfigError);
}

TEST_CASE("sphere: the inverse_r profile has M(<r) = r^2 to the stretched lattice's discreteness", "[ic_sphere]") {
  // Evrard's N ~ 1e4 with the symmetric and the paper's offset lattice.
  for (const Vec3& off : {Vec3(0, 0, 0), Vec3(0.375, 0.25, 0.0)}) {
    Generated g;
    generate(g, {{"particles", 10000LL}, {"lattice_offset", off}, {"profile", std::string("inverse_r")}});
    const Particles& p = g.state.particles;
    INFO("offset " << off.transpose() << ", N = " << p.size());
    REQUIRE(std::abs(static_cast<double>(p.size()) - 10000.0) <= 48 + 0.005 * 10000);
    CHECK(g.log.lines.back().find("stretched radially to rho ~ 1/r") != std::string::npos);
    std::vector<double> r(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) r[i] = radius_of(p, i);
    std::sort(r.begin(), r.end());
    const double a = std::cbrt(2.0 * 4.0 * constants::pi / 3.0 / p.size());  // spacing of the uniform lattice
    // The outermost shell lies in (R - a, R] before the stretch, so in ((R - a)^{3/2}, R] after it.
    CHECK(r.back() <= 1.0 + 1e-12);
    CHECK(r.back() > std::pow(1.0 - a, 1.5));
    // The stretch r = r_u^{3/2} is monotone in radius, so the count inside r is the uniform ball's count inside
    // r_u = r^{2/3}: M(<r) - r^2 = M_u(<r_u) - r_u^3, bounded as in the uniform test by the lattice surface term
    // 3 r_u^2 (a/4) plus one shell (48/N), here at r_u = r^{2/3}. (The centre-of-mass shift is zero for o = 0
    // and ~4e-4 for the offset lattice, second order in M(<r).) At N = 1e4, a = 0.094: the bound is 0.003 at
    // r = 0.05 and 0.022 at r = 1, against a Poisson noise of sqrt(r^2 (1 - r^2) / N) <= 0.005 for random
    // placement, so the lattice is held to a bound comparable to what a random sphere would reach by chance.
    double worst = 0;
    for (double x = 0.05; x <= 1.0 + 1e-12; x += 0.05) {
      const double m = static_cast<double>(std::lower_bound(r.begin(), r.end(), x) - r.begin()) / p.size();
      const double ru = std::cbrt(x * x);
      const double bound = 3.0 * ru * ru * a / 4.0 + 48.0 / p.size();
      INFO("r = " << x << ": M(<r) = " << m << " against " << x * x << ", bound " << bound);
      CHECK(std::abs(m - x * x) < bound);
      worst = std::max(worst, std::abs(m - x * x) / bound);
    }
    INFO("worst |M - r^2| / bound = " << worst);
    CHECK(worst < 1.0);
    // Mass 1, centre of mass at the origin, equal masses, as for the uniform ball.
    double mass = 0;
    Vec3 com = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      mass += p.m[i];
      com += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
    }
    CHECK(std::abs(mass - 1.0) < 2.3e-16 * p.size());
    CHECK(com.norm() < 1e-14);
  }
}

TEST_CASE("sphere: the stretch keeps directions and count - maps r_u to r_u^{3/2}", "[ic_sphere]") {
  Generated u, s;
  generate(u, {{"particles", 4000LL}});
  generate(s, {{"particles", 4000LL}, {"profile", std::string("inverse_r")}});
  const Particles& pu = u.state.particles;
  const Particles& ps = s.state.particles;
  REQUIRE(pu.size() == ps.size());
  for (std::size_t i = 0; i < pu.size(); ++i) {
    const double ru = radius_of(pu, i), rs = radius_of(ps, i);
    CHECK(rs == Approx(std::pow(ru, 1.5)).margin(1e-15));
    // Directions kept (the central point, at 1e-17 after the round-off centre-of-mass shift, has none).
    if (ru > 1e-6) CHECK(ps.x[i] / rs == Approx(pu.x[i] / ru).margin(1e-14));
  }
}

TEST_CASE("sphere: internal_energy sets u instead of T - not both", "[ic_sphere]") {
  Generated g;
  generate(g, {{"particles", 500LL}, {"internal_energy", 0.05}, {"profile", std::string("inverse_r")}});
  const Particles& p = g.state.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.u[i] == 0.05);
    CHECK(std::isnan(p.T[i]));  // the EOS reports T from u
  }
  Generated t;
  generate(t, {{"particles", 500LL}});
  CHECK(std::isnan(t.state.particles.u[0]));  // without it, T (default 10 K) is given and the EOS sets u
  CHECK(t.state.particles.T[0] == 10.0);
  Generated bad;
  CHECK_THROWS_AS(generate(bad, {{"internal_energy", 0.05}, {"temperature", 30.0}}), ConfigError);
}

TEST_CASE("sphere: m2_amplitude gives rho0 [1 + A cos 2 phi] (the Boss-Bodenheimer perturbation)", "[ic_sphere]") {
  Generated g0, g;
  generate(g0, {{"particles", ParamValue(20000LL)}});
  generate(g, {{"particles", ParamValue(20000LL)}, {"m2_amplitude", ParamValue(0.1)}});
  const Particles& p = g.state.particles;
  REQUIRE(p.size() == g0.state.particles.size());
  // For rho ~ 1 + A cos 2 phi the mean of cos 2 phi over the mass is A/2 and that of sin 2 phi 0;
  // the unperturbed lattice's own mean is its discreteness (measured below), which the perturbed
  // one carries as well: tolerance 5e-3 on 0.05.
  double c = 0, sn = 0, c0 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double phi = std::atan2(p.y[i], p.x[i]);
    c += std::cos(2 * phi);
    sn += std::sin(2 * phi);
    const Particles& q = g0.state.particles;
    c0 += std::cos(2 * std::atan2(q.y[i], q.x[i]));
  }
  const double n = static_cast<double>(p.size());
  INFO("<cos 2phi> " << c / n << " (unperturbed " << c0 / n << "), <sin 2phi> " << sn / n);
  CHECK(std::abs(c / n - 0.05) < 5e-3);
  CHECK(std::abs(sn / n) < 5e-3);
  CHECK(std::abs(c0 / n) < 5e-3);
  // Only the azimuth moves: each particle keeps its cylindrical radius and z.
  for (std::size_t i = 0; i < p.size(); i += 97) {
    const Particles& q = g0.state.particles;
    CHECK(std::hypot(p.x[i], p.y[i]) == Approx(std::hypot(q.x[i], q.y[i])).margin(1e-12));
    CHECK(p.z[i] == Approx(q.z[i]).margin(1e-12));
  }
}

namespace {

// The particles of g at r <= R (the cloud) and beyond (the background), and the background's mass
// in the shell r0 < r <= r1.
struct Split {
  std::size_t cloud = 0, background = 0;
  double r_cloud_max = 0, r_background_min = 1e300, r_background_max = 0;
};

Split split(const Particles& p, std::size_t n_cloud) {
  Split s;
  s.cloud = n_cloud;
  s.background = p.size() - n_cloud;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = radius_of(p, i);
    if (i < n_cloud) {
      s.r_cloud_max = std::max(s.r_cloud_max, r);
    } else {
      s.r_background_min = std::min(s.r_background_min, r);
      s.r_background_max = std::max(s.r_background_max, r);
    }
  }
  return s;
}

double mass_between(const Particles& p, std::size_t first, double r0, double r1) {
  double m = 0;
  for (std::size_t i = first; i < p.size(); ++i) {
    const double r = radius_of(p, i);
    if (r > r0 && r <= r1) m += p.m[i];
  }
  return m;
}

}  // namespace

// The background is a bcc lattice like the cloud's, so its counts carry the same lattice surface
// term: a shell r0 < r <= r1 of a lattice of spacing a_bg holds its volume's worth of points to
// within 3 (r0^2 + r1^2) (a_bg/4) / (r1^3 - r0^3) of that count (relative; the bound the uniform
// test uses, at both surfaces), plus a shell of 48 points.
TEST_CASE("sphere: a low-density background: mass, density ratio, no overlap, pressure balance, at rest",
          "[ic_sphere]") {
  for (const auto& [ratio, outer] : {std::pair{0.01, 2.0}, std::pair{0.1, 1.5}}) {
    Generated cloud, g;
    generate(cloud, {{"particles", 20000LL}, {"omega", 0.5}, {"temperature", 70.0}});
    generate(g, {{"particles", 20000LL}, {"omega", 0.5}, {"temperature", 70.0},
                 {"background_density_ratio", ratio}, {"background_radius", outer}});
    const Particles& p = g.state.particles;
    const Particles& c = cloud.state.particles;
    const std::size_t n = c.size();
    INFO("ratio " << ratio << ", outer radius " << outer << " R: " << p.size() - n << " background particles");
    // The cloud is made as without a background, bit for bit, and the background lies outside it.
    REQUIRE(p.size() > n);
    CHECK(std::equal(c.x.begin(), c.x.end(), p.x.begin()));
    CHECK(std::equal(c.vy.begin(), c.vy.end(), p.vy.begin()));
    const Split s = split(p, n);
    CHECK(s.r_cloud_max <= 1.0);
    CHECK(s.r_background_min > s.r_cloud_max);
    CHECK(s.r_background_max <= outer);
    // Equal masses; the background's mass is ratio x rho0 x its volume to the lattice's surface term.
    CHECK(std::equal(p.m.begin() + 1, p.m.end(), p.m.begin()));
    const double rho0 = 1.0 / (4.0 / 3.0 * constants::pi);
    const double a_bg = std::cbrt(2.0 * p.m[0] / (ratio * rho0));
    auto expected = [&](double r0, double r1) { return ratio * rho0 * 4.0 / 3.0 * constants::pi * (r1 * r1 * r1 - r0 * r0 * r0); };
    auto bound = [&](double r0, double r1) {
      return 3.0 * (r0 * r0 + r1 * r1) * (a_bg / 4.0) / (r1 * r1 * r1 - r0 * r0 * r0) + 48.0 * p.m[0] / expected(r0, r1);
    };
    const double m_bg = mass_between(p, n, 1.0, outer);
    INFO("background mass " << m_bg << " against " << expected(1.0, outer) << " (relative bound " << bound(1.0, outer) << ")");
    CHECK(std::abs(m_bg / expected(1.0, outer) - 1.0) < bound(1.0, outer));
    // The density ratio measured in the background's middle third, away from both of its surfaces.
    const double r0 = 1.0 + (outer - 1.0) / 3.0, r1 = 1.0 + 2.0 * (outer - 1.0) / 3.0;
    const double measured = mass_between(p, n, r0, r1) / (4.0 / 3.0 * constants::pi * (r1 * r1 * r1 - r0 * r0 * r0)) / rho0;
    INFO("density ratio measured in " << r0 << " < r <= " << r1 << ": " << measured);
    CHECK(std::abs(measured / ratio - 1.0) < bound(r0, r1));
    // Pressure balance (T = T_cloud / ratio), at rest; the whole set's centre of mass at the origin.
    Vec3 com = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) com += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
    CHECK(com.norm() < 1e-14);
    for (std::size_t i = n; i < p.size(); ++i) {
      CHECK(p.T[i] == Approx(70.0 / ratio).epsilon(1e-15));
      CHECK(p.vx[i] == 0.0);
      CHECK(p.vy[i] == 0.0);
    }
    // The memory estimate counts the background.
    SphereIC ic(testing::resolve_params(SphereIC::describe(), {{"particles", 20000LL}, {"background_density_ratio", ratio},
                                                                 {"background_radius", outer}}),
                RunContext{});
    CHECK(static_cast<double>(ic.particle_count()) == Approx(static_cast<double>(p.size())).epsilon(0.05));
    CHECK(g.log.lines.back().find("background of density ratio") != std::string::npos);
  }
}

TEST_CASE("sphere: the background with internal_energy, with rho ~ 1/r, and its errors", "[ic_sphere]") {
  Generated g;
  generate(g, {{"particles", 4000LL}, {"internal_energy", 0.05}, {"background_density_ratio", 0.05}});
  const Particles& p = g.state.particles;
  Generated cloud;
  generate(cloud, {{"particles", 4000LL}, {"internal_energy", 0.05}});
  const std::size_t n = cloud.state.particles.size();
  REQUIRE(p.size() > n);
  CHECK(p.u[n] == Approx(0.05 / 0.05).epsilon(1e-15));  // u_bg = u / ratio: (gamma - 1) rho u balanced
  CHECK(std::isnan(p.T[n]));
  // rho ~ 1/r: rho0 is the density at R, M / (2 pi R^3), 2/3 of the mean; the background's spacing follows.
  Generated e;
  generate(e, {{"particles", 4000LL}, {"profile", std::string("inverse_r")}, {"background_density_ratio", 0.05}});
  const std::size_t ne = e.state.particles.size() - n;
  const std::size_t nu = p.size() - n;
  INFO("background particles: inverse_r " << ne << ", uniform " << nu);
  CHECK(static_cast<double>(ne) == Approx(2.0 / 3.0 * static_cast<double>(nu)).epsilon(0.15));
  Generated bad;
  CHECK_THROWS_AS(generate(bad, {{"background_radius", 1.5}}), ConfigError);  // without a ratio
  // A ratio of 0 with a radius is no background.
  Generated none;
  generate(none, {{"particles", 500LL}, {"background_density_ratio", 0.0}, {"background_radius", 2.0}});
  Generated plain;
  generate(plain, {{"particles", 500LL}});
  CHECK(none.state.particles.size() == plain.state.particles.size());
  // The ranges the core validates the run file against: 0 <= ratio <= 1, 1 < radius <= 100; no
  // ratio by default (the resolved configuration then leaves both keys out).
  const ParamSpec spec = SphereIC::describe();
  const ParamDef* ratio = spec.find("background_density_ratio");
  const ParamDef* radius = spec.find("background_radius");
  REQUIRE((ratio && radius));
  CHECK((ratio->min == 0.0 && ratio->max == 1.0 && !ratio->min_exclusive && !ratio->default_value));
  CHECK((radius->min == 1.0 && radius->min_exclusive && radius->max == 100.0));
  // A shell too thin for the background's lattice: a located error, not an empty background.
  CHECK_THROWS_WITH(generate(bad, {{"particles", 500LL}, {"background_density_ratio", 0.001},
                                   {"background_radius", 1.05}}),
                    Catch::Contains("no background particle"));
}
