// Tests of the box lattice: counts, masses, positions, centre of mass, uniformity, periodic domains
// (including a two-section Sod tube), energies, errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lattice_ic.hpp"
#include <cloudfall/testing.hpp>

using namespace cloudfall;
using cloudfall::plugins::LatticeIC;

namespace {

using Given = std::initializer_list<std::pair<std::string, ParamValue>>;

// Apply a list of lattice sections in order, as the core does with a list of initial conditions.
State run_sections(std::initializer_list<Given> sections) {
  State state;
  ParticleBuilder b(state.particles);
  for (const Given& g : sections) {
    LatticeIC ic(testing::resolve_params(LatticeIC::describe(), g), RunContext{});
    ic.generate(b, state);
  }
  return state;
}

double total_mass(const Particles& p) {
  double m = 0;
  for (double mi : p.m) m += mi;
  return m;
}

Vec3 centre_of_mass(const Particles& p) {
  Vec3 c = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) c += p.m[i] * Vec3(p.x[i], p.y[i], p.z[i]);
  return c / total_mass(p);
}

}  // namespace

TEST_CASE("lattice: counts from the requested number", "[ic_lattice]") {
  CHECK(run_sections({{{"particles", 1000LL}}}).particles.size() == 1000);
  CHECK(run_sections({{{"particles", 2000LL}, {"type", std::string("bcc")}}}).particles.size() == 2000);
  // A 2 x 1 x 1 box: spacing (2/2000)^(1/3) = 0.1, so 20 x 10 x 10 cells.
  CHECK(run_sections({{{"particles", 2000LL}, {"box_max", Vec3(2, 1, 1)}}}).particles.size() == 2000);
  // 1100 requested in a cube: 10.3 cells per axis rounds to 10.
  CHECK(run_sections({{{"particles", 1100LL}}}).particles.size() == 1000);
}

TEST_CASE("lattice: mass = density x volume - centre of mass at the box centre", "[ic_lattice]") {
  for (const std::string type : {"cubic", "bcc"}) {
    const State s = run_sections({{{"type", type}, {"spacing", 0.1}, {"density", 3.0},
                                   {"box_min", Vec3(-0.5, -1.0, -0.5)}, {"box_max", Vec3(0.5, 1.0, 0.5)}}});
    const Particles& p = s.particles;
    INFO(type);
    CHECK(p.size() == (type == "bcc" ? 2u : 1u) * 10 * 20 * 10);
    CHECK(total_mass(p) == Approx(3.0 * 2.0).epsilon(1e-13));
    CHECK(centre_of_mass(p).norm() < 1e-14);  // symmetric lattice in a box centred on the origin
    CHECK(std::equal(p.m.begin() + 1, p.m.end(), p.m.begin()));
  }
}

TEST_CASE("lattice: positions - neighbour distances and seamless periodic images", "[ic_lattice]") {
  const State cubic = run_sections({{{"spacing", 0.25}}});
  const Particles& c = cubic.particles;
  REQUIRE(c.size() == 64);
  CHECK(*std::min_element(c.x.begin(), c.x.end()) == Approx(0.125));
  CHECK(*std::max_element(c.x.begin(), c.x.end()) == Approx(0.875));
  // bcc: nearest neighbours at (√3/2) a, and the gap across a face equals the gap inside (a/2 along x).
  const State bcc = run_sections({{{"spacing", 0.25}, {"type", std::string("bcc")}}});
  const Particles& b = bcc.particles;
  REQUIRE(b.size() == 128);
  double nearest = 1e9;
  for (std::size_t i = 1; i < b.size(); ++i)
    nearest = std::min(nearest, std::sqrt(std::pow(b.x[i] - b.x[0], 2) + std::pow(b.y[i] - b.y[0], 2) +
                                          std::pow(b.z[i] - b.z[0], 2)));
  CHECK(nearest == Approx(std::sqrt(3.0) / 2 * 0.25).epsilon(1e-12));
  const double xmin = *std::min_element(b.x.begin(), b.x.end()), xmax = *std::max_element(b.x.begin(), b.x.end());
  CHECK(xmin + (1.0 - xmax) == Approx(0.125).epsilon(1e-12));
}

TEST_CASE("lattice: uniform density - every octant holds an eighth", "[ic_lattice]") {
  for (const std::string type : {"cubic", "bcc"}) {
    const State s = run_sections({{{"type", type}, {"spacing", 0.125}}});
    const Particles& p = s.particles;
    std::size_t octant[8] = {};
    for (std::size_t i = 0; i < p.size(); ++i) ++octant[(p.x[i] > 0.5) + 2 * (p.y[i] > 0.5) + 4 * (p.z[i] > 0.5)];
    for (std::size_t o : octant) CHECK(o == p.size() / 8);  // exact: 8 cells per axis is even
  }
}

TEST_CASE("lattice: a Sod tube from two sections - equal masses - periodic in y and z", "[ic_lattice]") {
  // Left: density 1, spacing 1/32; right: density 1/8, spacing 1/16 -> equal particle masses.
  const State s = run_sections({
      {{"box_min", Vec3(-1, 0, 0)}, {"box_max", Vec3(0, 0.25, 0.25)}, {"spacing", 1.0 / 32}, {"density", 1.0},
       {"internal_energy", 2.5}, {"periodic", std::string("yz")}},
      {{"box_min", Vec3(0, 0, 0)}, {"box_max", Vec3(1, 0.25, 0.25)}, {"spacing", 1.0 / 16}, {"density", 0.125},
       {"internal_energy", 2.0}, {"periodic", std::string("yz")}, {"velocity", Vec3(0.1, 0, 0)}},
  });
  const Particles& p = s.particles;
  CHECK(p.size() == 32 * 8 * 8 + 16 * 4 * 4);
  CHECK(*std::max_element(p.m.begin(), p.m.end()) == Approx(*std::min_element(p.m.begin(), p.m.end())));
  CHECK(total_mass(p) == Approx(0.25 * 0.25 * (1.0 + 0.125)).epsilon(1e-13));
  CHECK(!p.domain.periodic[0]);
  CHECK(p.domain.periodic[1]);
  CHECK(p.domain.periodic[2]);
  CHECK(p.domain.lo[1] == 0.0);
  CHECK(p.domain.hi[1] == 0.25);
  CHECK(p.u.front() == 2.5);
  CHECK(p.u.back() == 2.0);
  CHECK(std::isnan(p.T.front()));  // given u: the EOS reports T
  CHECK(p.vx.back() == 0.1);
  CHECK(p.vx.front() == 0.0);
}

TEST_CASE("lattice: periodic extents join when they abut and conflict otherwise", "[ic_lattice]") {
  const State s = run_sections({
      {{"box_min", Vec3(-1, 0, 0)}, {"box_max", Vec3(0, 1, 1)}, {"spacing", 0.25}, {"periodic", std::string("xyz")}},
      {{"box_min", Vec3(0, 0, 0)}, {"box_max", Vec3(1, 1, 1)}, {"spacing", 0.5}, {"periodic", std::string("xyz")}},
  });
  CHECK(s.particles.domain.periodic[0]);
  CHECK(s.particles.domain.lo[0] == -1.0);
  CHECK(s.particles.domain.hi[0] == 1.0);
  // A second section periodic in y over a different extent.
  CHECK_THROWS_AS(run_sections({{{"periodic", std::string("y")}},
                                {{"box_min", Vec3(0, 0, 1)}, {"box_max", Vec3(1, 2, 2)}, {"periodic", std::string("y")}}}),
                  ConfigError);
  // A section sticking out of an existing periodic extent.
  CHECK_THROWS_AS(run_sections({{{"periodic", std::string("y")}},
                                {{"box_min", Vec3(1, 0, 0)}, {"box_max", Vec3(2, 1.5, 1)}}}),
                  ConfigError);
}

TEST_CASE("lattice: bad parameters are configuration errors", "[ic_lattice]") {
  CHECK_THROWS_AS(run_sections({{{"periodic", std::string("xq")}}}), ConfigError);
  CHECK_THROWS_AS(run_sections({{{"periodic", std::string("xx")}}}), ConfigError);
  CHECK_THROWS_AS(run_sections({{{"spacing", 0.1}, {"particles", 10LL}}}), ConfigError);
  CHECK_THROWS_AS(run_sections({{{"internal_energy", 1.0}, {"temperature", 10.0}}}), ConfigError);
  CHECK_THROWS_AS(run_sections({{{"box_min", Vec3(0, 2, 0)}}}), ConfigError);
  CHECK_THROWS_AS(run_sections({{{"v_equator", 1.0}}}), ConfigError);
  CHECK_NOTHROW(run_sections({{{"periodic", std::string("zx")}}}));
}
