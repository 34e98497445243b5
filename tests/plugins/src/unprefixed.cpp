// A gravity plugin whose file lacks the cf_ prefix (libgravity_unprefixed.so): the host must warn
// about it, with the file name it would load, instead of ignoring it.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/gravity.hpp>

class Unprefixed final : public cloudfall::Gravity {
 public:
  static cloudfall::ParamSpec describe() { return cloudfall::ParamSpec("unprefixed", "fixture: no cf_ prefix"); }
  Unprefixed(const cloudfall::Params&, const cloudfall::RunContext&) {}
  void accelerations(cloudfall::State&) override {}
};

CLOUDFALL_PLUGIN(Unprefixed, "unprefixed", "0.0.1")
