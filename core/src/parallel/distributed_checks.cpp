#include "distributed_checks.hpp"

#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"
#include "cloudfall/roles/initial_conditions.hpp"

namespace cloudfall::core {

void check_distributed_support(const ModuleSet& modules, const RunConfig& config) {
  const Comm& w = world();
  if (!w.distributed()) return;
  const std::string ranks = std::to_string(w.size()) + " ranks";
  std::string refused;
  for (const auto& m : modules.modules) {
    if (m.role == InitialConditions::role || m.get()->supports_distributed()) continue;
    refused += (refused.empty() ? "" : ", ") + m.role + " '" + m.name() + "'";
  }
  if (!refused.empty())
    throw ConfigError(config.file + ": this run is on " + ranks + " (mpirun), but " + refused +
                      (refused.find(',') == std::string::npos ? " does" : " do") +
                      " not support distributed runs yet; run it without mpirun (one process, OpenMP threads), "
                      "or choose modules that do (docs/mpi.md lists them)");
}

}  // namespace cloudfall::core
