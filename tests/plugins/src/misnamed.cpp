// A library whose file name (libcf_hydro_misnamed.so) does not match the name it declares.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/hydro.hpp>

class Misnamed final : public cloudfall::Hydro {
 public:
  static cloudfall::ParamSpec describe() { return cloudfall::ParamSpec("other_name", "fixture: misnamed"); }
  Misnamed(const cloudfall::Params&, const cloudfall::RunContext&) {}
  void density(cloudfall::State&) override {}
  void forces(cloudfall::State&) override {}
};

CLOUDFALL_PLUGIN(Misnamed, "other_name", "0.0.1")
