// A gravity plugin that throws in its stage: the host must name the plugin and the stage.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/gravity.hpp>

#include <stdexcept>

class Throwing final : public cloudfall::Gravity {
 public:
  static cloudfall::ParamSpec describe() {
    cloudfall::ParamSpec s("throwing", "fixture: throws in accelerations()");
    s.optional<long long>("after_calls", 0, "calls that succeed before it throws").min(0);
    return s;
  }
  Throwing(const cloudfall::Params& p, const cloudfall::RunContext&) : left_(p.get<long long>("after_calls")) {}
  void accelerations(cloudfall::State&) override {
    if (left_-- <= 0) throw std::runtime_error("deliberate failure");
  }
  double dt_limit(const cloudfall::State&) const override { return 0.01; }

 private:
  long long left_;
};

CLOUDFALL_PLUGIN(Throwing, "throwing", "0.0.1")
