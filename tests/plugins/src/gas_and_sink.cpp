// Fixture initial conditions with two particle types: a cold, uniform random ball of gas and one
// sink particle (type 3) on an orbit through it. For the particle-type tests.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/initial_conditions.hpp>

#include <cmath>
#include <random>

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
    return s;
  }
  GasAndSink(const cloudfall::Params& p, const cloudfall::RunContext&) : p_(p) {}

  void generate(cloudfall::ParticleBuilder& b, const cloudfall::State&) override {
    const auto n = p_.get<long long>("particles");
    const double m_sink = p_.get<double>("sink_mass");
    std::mt19937_64 rng(static_cast<unsigned long long>(p_.get<long long>("seed")));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (long long k = 0; k < n;) {
      cloudfall::Vec3 x(u(rng), u(rng), u(rng));
      if (x.squaredNorm() > 1.0) continue;
      b.add(x, cloudfall::Vec3::Zero(), (1.0 - m_sink) / static_cast<double>(n), 10.0);
      ++k;
    }
    b.add_particle(cloudfall::ParticleType::Sink, p_.get<cloudfall::Vec3>("sink_position"),
                   p_.get<cloudfall::Vec3>("sink_velocity"), m_sink, p_.get<double>("sink_softening"));
  }

 private:
  cloudfall::Params p_;
};

}  // namespace

CLOUDFALL_PLUGIN(GasAndSink, "gas_and_sink", "0.0.1")
