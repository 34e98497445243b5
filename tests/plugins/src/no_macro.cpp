// A gravity module whose author forgot CLOUDFALL_PLUGIN: the host must name the macro.
#include <cloudfall/roles/gravity.hpp>

class NoMacro final : public cloudfall::Gravity {
 public:
  void accelerations(cloudfall::State&) override {}
};

// Something the library exports, so that it is not empty.
extern "C" __attribute__((visibility("default"))) int cloudfall_fixture_no_macro() {
  NoMacro m;
  return static_cast<int>(sizeof m);
}
