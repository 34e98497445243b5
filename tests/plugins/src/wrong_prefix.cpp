// A gravity plugin in a file with the hydro prefix (libcf_hydro_wrong_prefix.so): the host must
// say which role it plays and what its file should be called.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/gravity.hpp>

class WrongPrefix final : public cloudfall::Gravity {
 public:
  static cloudfall::ParamSpec describe() { return cloudfall::ParamSpec("wrong_prefix", "fixture: gravity, hydro prefix"); }
  WrongPrefix(const cloudfall::Params&, const cloudfall::RunContext&) {}
  void accelerations(cloudfall::State&) override {}
};

CLOUDFALL_PLUGIN(WrongPrefix, "wrong_prefix", "0.0.1")
