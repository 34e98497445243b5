// Fixture plugin of the test-defined `tracer` role: counts the steps it has seen into a metric.
#include <cloudfall/plugin.hpp>

#include "tracer_role.hpp"

namespace {

class Counter final : public cloudfall::fixtures::Tracer {
 public:
  static cloudfall::ParamSpec describe() {
    cloudfall::ParamSpec s("counter", "counts the steps it is called after");
    s.optional<long long>("every", 1, "count every this many steps").min(1);
    return s;
  }
  Counter(const cloudfall::Params& p, const cloudfall::RunContext&) : every_(p.get<long long>("every")) {}
  void setup(cloudfall::State& s) override { calls_metric_ = s.declare_metric("tracer.calls", "calls so far"); }
  void trace(cloudfall::State& s) override {
    if (s.step() % every_ == 0) ++calls_;
    s.set_metric(calls_metric_, static_cast<double>(calls_));
  }

 private:
  long long every_;
  long long calls_ = 0;
  cloudfall::MetricHandle calls_metric_;
};

}  // namespace

CLOUDFALL_PLUGIN(Counter, "counter", "0.0.1")
