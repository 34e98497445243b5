// The bins of individual time steps (core/src/run/time_bins.hpp): assignment, the block-step and
// synchronisation rules, the limiter's wake-ups, the checkpoint round trip.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "time_bins.hpp"

using cloudfall::ParticleType;
using cloudfall::Particles;
using cloudfall::core::TimeBins;

namespace {

Particles gas(std::size_t n) {
  Particles p;
  cloudfall::core::declare_time_step_fields(p);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.id[i] = static_cast<std::int64_t>(i);
  return p;
}

}  // namespace

TEST_CASE("a particle gets the largest power-of-two fraction of the cycle below its limit", "[time_bins]") {
  Particles p = gas(5);
  TimeBins b;
  b.init(p, 10, 2);
  b.begin_cycle(1.0);
  const std::vector<double> limit = {2.0, 1.0, 0.5, 0.3, 0.01};
  (void)b.first_view();
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), true).refused);
  const auto& bin = b.bins(ParticleType::Gas);
  CHECK(bin[0] == 0);  // the cycle itself is the largest step
  CHECK(bin[1] == 0);  // exactly the limit
  CHECK(bin[2] == 1);
  CHECK(bin[3] == 2);  // 0.25 <= 0.3
  CHECK(bin[4] == 7);  // 1/128 = 0.0078 <= 0.01
  CHECK(b.step(ParticleType::Gas, 4) == 1.0 / 128);
}

TEST_CASE("a step below cycle / 2^max_bins is refused, naming the particle", "[time_bins]") {
  Particles p = gas(2);
  TimeBins b;
  b.init(p, 4, 2);
  b.begin_cycle(1.0);
  const std::vector<double> limit = {1.0, 1.0 / 17};
  const TimeBins::Refusal r = b.assign(ParticleType::Gas, limit.data(), true);
  CHECK(r.refused);
  CHECK(r.index == 1);
  CHECK(r.limit == 1.0 / 17);
}

TEST_CASE("every bin is active on the multiples of its step, all together at the cycle's end", "[time_bins]") {
  const int K = 4;
  Particles p = gas(K + 1);
  TimeBins b;
  b.init(p, K, 0);
  b.begin_cycle(1.0);
  std::vector<double> limit(K + 1);
  for (int i = 0; i <= K; ++i) limit[static_cast<std::size_t>(i)] = std::ldexp(1.0, -i);  // particle i in bin i
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), true).refused);
  std::vector<int> updates(K + 1, 0);
  int substeps = 0;
  while (!b.at_cycle_end()) {
    (void)b.starting_view();
    const std::int64_t next = b.next_end();
    CHECK(next - b.now() == 1);  // bin K's step is one tick
    b.advance_to(next);
    const cloudfall::ActiveSet a = b.ending_view();
    ++substeps;
    for (std::size_t k = 0; k < a.count(ParticleType::Gas, p.size()); ++k) ++updates[a.at(ParticleType::Gas, k)];
    for (std::size_t i = 0; i < p.size(); ++i)  // active exactly when the clock is on a multiple of its step
      CHECK(a.gas_active(i) == (b.now() % b.ticks(static_cast<int>(i)) == 0));
    if (b.at_cycle_end()) CHECK(a.all());
    else REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), false).refused);
  }
  CHECK(substeps == 16);
  for (int i = 0; i <= K; ++i) CHECK(updates[static_cast<std::size_t>(i)] == (1 << i));
}

TEST_CASE("a step grows by one bin at a time and only where the clock allows it", "[time_bins]") {
  Particles p = gas(2);
  TimeBins b;
  b.init(p, 6, 0);
  b.begin_cycle(1.0);
  std::vector<double> limit = {1.0 / 64, 1.0 / 64};
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), true).refused);
  REQUIRE(b.bins(ParticleType::Gas)[0] == 6);
  // After one step (tick 1 of 64) both ask for the whole cycle.
  (void)b.starting_view();
  b.advance_to(b.next_end());
  (void)b.ending_view();
  limit = {1.0, 1.0};
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), false).refused);
  CHECK(b.bins(ParticleType::Gas)[0] == 6);  // tick 1 is a multiple of bin 6's step only
  (void)b.starting_view();
  b.advance_to(b.next_end());  // tick 2
  (void)b.ending_view();
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), false).refused);
  CHECK(b.bins(ParticleType::Gas)[0] == 5);  // twice the last step, and tick 2 allows it
}

TEST_CASE("the limiter keeps a particle within the factor of its neighbours and wakes slow ones", "[time_bins]") {
  Particles p = gas(3);
  TimeBins b;
  b.init(p, 6, 2);
  b.begin_cycle(1.0);
  const std::vector<double> limit = {1.0, 1.0, 1.0 / 64};
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), true).refused);
  REQUIRE(b.bins(ParticleType::Gas)[0] == 0);
  // Sub-step 1 (tick 1): particle 2 (bin 6) sees particle 0 as a neighbour.
  (void)b.starting_view();
  b.advance_to(b.next_end());
  cloudfall::ActiveSet a = b.ending_view();
  REQUIRE(a.gas_active(2));
  REQUIRE_FALSE(a.gas_active(0));
  a.raise_wake(2, 0);
  a.raise_wake(2, 2);
  std::vector<std::size_t> woken;
  double dt_old = 0, dt_new = 0, elapsed = 0;
  REQUIRE_FALSE(b.assign(ParticleType::Gas, limit.data(), false).refused);
  CHECK(b.bins(ParticleType::Gas)[2] == 6);
  const std::size_t n = b.apply_wakes([&](std::size_t j, double o, double w, double e) {
    woken.push_back(j);
    dt_old = o, dt_new = w, elapsed = e;
  });
  CHECK(n == 1);
  REQUIRE(woken == std::vector<std::size_t>{0});
  CHECK(b.bins(ParticleType::Gas)[0] == 4);  // bin 6 - 2
  CHECK(dt_old == 1.0);
  CHECK(elapsed == 1.0 / 64);
  CHECK(dt_new == 4.0 / 64);  // its step now ends on the next multiple of bin 4's step (tick 4)
  CHECK(b.step(ParticleType::Gas, 0) == 4.0 / 64);
  // The wake is cleared: the next sub-step wakes nobody.
  (void)b.starting_view();
  b.advance_to(b.next_end());
  (void)b.ending_view();
  CHECK(b.apply_wakes([](std::size_t, double, double, double) {}) == 0);
}

TEST_CASE("bins and steps survive the TimeBin and TimeStep fields (checkpoints)", "[time_bins]") {
  Particles p = gas(4);
  TimeBins a;
  a.init(p, 8, 2);
  a.begin_cycle(0.5);
  const std::vector<double> limit = {1.0, 0.2, 0.01, 0.003};
  REQUIRE_FALSE(a.assign(ParticleType::Gas, limit.data(), true).refused);
  a.store(p);
  TimeBins b;
  b.init(p, 8, 2);
  b.begin_cycle(0.5);
  b.load(p);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(b.bins(ParticleType::Gas)[i] == a.bins(ParticleType::Gas)[i]);
    CHECK(b.step(ParticleType::Gas, i) == a.step(ParticleType::Gas, i));
  }
  // A cycle of another length (a resume with a new end time) keeps the steps.
  TimeBins c;
  c.init(p, 8, 2);
  c.begin_cycle(0.25);
  c.load(p);
  for (std::size_t i = 0; i < 4; ++i) CHECK(c.step(ParticleType::Gas, i) == std::min(0.25, a.step(ParticleType::Gas, i)));
}
