// Fixture initial conditions with two particle types: a cold, uniform random ball of gas and one
// sink particle (type 3) on an orbit through it (or `sinks` of them, each 0.1 further along y).
// With `sink_fields: true` it declares on the sink set the fields the sink plugin declares
// (AccretionRadius, FormationTime, Spin, AccretedMass, AccretionRate) and fills them with values
// of each sink's index, for the tests of the sink output (tests/unit/test_sink_output.cpp).
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/initial_conditions.hpp>

#include <cmath>
#include <random>

#include "sink_fields.hpp"

namespace {

class GasAndSink final : public cloudfall::InitialConditions {
 public:
  static cloudfall::ParamSpec describe() {
    cloudfall::ParamSpec s("gas_and_sink", "uniform gas ball of mass 1 - sink_mass and one sink particle");
    s.optional<long long>("particles", 200, "gas particles").min(1);
    s.optional<double>("sink_mass", 0.1, "mass of the sink (code units)").min_exclusive(0.0).max(0.9);
    s.optional<cloudfall::Vec3>("sink_position", cloudfall::Vec3(0.3, 0.0, 0.0), "where the sink starts");
    s.optional<cloudfall::Vec3>("sink_velocity", cloudfall::Vec3(0.0, 0.5, 0.1), "its velocity");
    s.optional<double>("sink_softening", 0.05, "the sink's softening length").min_exclusive(0.0);
    s.optional<long long>("seed", 1, "random seed").fallback("run.seed");
    s.optional<long long>("sinks", 1, "how many sinks").min(0).max(4);
    s.optional<bool>("sink_fields", false, "declare the sink plugin's fields on the sink set");
    return s;
  }
  GasAndSink(const cloudfall::Params& p, const cloudfall::RunContext&) : p_(p) {
    if (static_cast<double>(p.get<long long>("sinks")) * p.get<double>("sink_mass") >= 1.0)
      p.error("sinks", "sinks x sink_mass must stay below the total mass 1");
  }

  void declare_fields(cloudfall::Particles& p) override {
    if (!p_.get<bool>("sink_fields")) return;
    sink_test::declare_sink_fields(p.sinks());
    p.sinks().declare({"Scratch", 1, "1", "not an output field", false});
  }

  void generate(cloudfall::ParticleBuilder& b, const cloudfall::State&) override {
    const auto n = p_.get<long long>("particles");
    const auto sinks = p_.get<long long>("sinks");
    const double m_sink = p_.get<double>("sink_mass");
    std::mt19937_64 rng(static_cast<unsigned long long>(p_.get<long long>("seed")));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (long long k = 0; k < n;) {
      cloudfall::Vec3 x(u(rng), u(rng), u(rng));
      if (x.squaredNorm() > 1.0) continue;
      b.add(x, cloudfall::Vec3::Zero(), (1.0 - static_cast<double>(sinks) * m_sink) / static_cast<double>(n), 10.0);
      ++k;
    }
    cloudfall::ParticleSet& s = b.particles().sinks();
    for (long long k = 0; k < sinks; ++k) {
      const std::size_t i = b.add_particle(cloudfall::ParticleType::Sink,
                                           p_.get<cloudfall::Vec3>("sink_position") + cloudfall::Vec3(0, 0.1 * k, 0),
                                           p_.get<cloudfall::Vec3>("sink_velocity"), m_sink, p_.get<double>("sink_softening"));
      if (!p_.get<bool>("sink_fields")) continue;
      const double q = static_cast<double>(k + 1);
      s.field("AccretionRadius")[i] = 0.01 * q;
      s.field("FormationTime")[i] = -0.5 * q;
      for (int c = 0; c < 3; ++c) s.field(cloudfall::kSpinField)[3 * i + static_cast<std::size_t>(c)] = 1e-3 * q * (c + 1);
      s.field("AccretedMass")[i] = 0.25 * m_sink * q;
      s.field("AccretionRate")[i] = 0.125 * q;
    }
  }

 private:
  cloudfall::Params p_;
};

}  // namespace

CLOUDFALL_PLUGIN(GasAndSink, "gas_and_sink", "0.0.1")
