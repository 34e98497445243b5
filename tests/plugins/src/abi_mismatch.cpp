// A plugin built against a different SDK ABI (compiled with CLOUDFALL_SDK_ABI=999): the host
// must refuse it after reading its stamp, before calling any of its code.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/gravity.hpp>

class AbiMismatch final : public cloudfall::Gravity {
 public:
  static cloudfall::ParamSpec describe() { return cloudfall::ParamSpec("abi_mismatch", "fixture: wrong ABI"); }
  AbiMismatch(const cloudfall::Params&, const cloudfall::RunContext&) {}
  void accelerations(cloudfall::State&) override {}
};

CLOUDFALL_PLUGIN(AbiMismatch, "abi_mismatch", "0.0.1")
