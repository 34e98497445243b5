// The open registry of roles: one table that the config validator, the CLI, the plugin manager and
// the scheduler all read (issue 9 item 1).
//
// A role is a small abstract class in sdk/include/cloudfall/roles/<name>.hpp with a static
// `role` (its name) and a static `role_info()` (its entry below); roles.hpp lists the built-in
// ones. Adding a role is that header plus one line in builtin_roles(); a program may also
// register a role of its own at run time (register_role) before it loads a run file.
#pragma once

#include <string>
#include <vector>

#include "cloudfall/export.hpp"

namespace cloudfall {

class Module;
class State;

// The generic points of a step at which the scheduler calls Module::run_stage, in this order
// within an evaluation (Density, Eos, Forces, Gravity, Sources) and after each step (AfterStep,
// then Analyse). Roles with a call of their own shape (initial conditions' generate, the
// integrator's step, cooling's implicit energy update) are driven through their class instead.
enum class Stage { Density, Eos, Forces, Gravity, Sources, AfterStep, Analyse };
inline constexpr Stage kEvaluationStages[] = {Stage::Density, Stage::Eos, Stage::Forces, Stage::Gravity,
                                              Stage::Sources};
// The name used in messages, that of the built-in roles' hook at that stage: "density", "update",
// "forces", "accelerations", "heat", "after_step", "analyse".
CLOUDFALL_API const char* stage_name(Stage s);

struct CLOUDFALL_API RoleInfo {
  std::string name;     // "gravity"; also the plugin stamp's role
  std::string section;  // the run file's section: "gravity"
  std::string prefix;   // the library file's prefix: libcf_<prefix>_<plugin>.so
  std::string doc;      // one line, for `cloudfall plugins` and the docs
  bool list = false;    // the section may be a list of modules
  int max_modules = 1;  // how many modules of this role one run may have (0: no limit)
  std::vector<Stage> stages;  // the generic stages its modules run in
  bool (*is_instance)(const Module*) = nullptr;  // the object implements the role's class
};

// Every role, built-in ones first, in the order the run file's sections are resolved (a
// parameter may fall back to the value of an earlier role's key).
CLOUDFALL_API const std::vector<RoleInfo>& roles();
// The role of that name or section, or null.
CLOUDFALL_API const RoleInfo* find_role(const std::string& name);
// The role of that name; throws Error naming the roles there are.
CLOUDFALL_API const RoleInfo& role_info(const std::string& name);
// Adds a role (e.g. a test fixture's). Throws Error if its name, section or prefix is taken or it
// lacks is_instance.
CLOUDFALL_API void register_role(const RoleInfo& info);

// For a role class R: is_instance tests `dynamic_cast<const R*>`.
template <class R>
bool is_role_instance(const Module* m) {
  return dynamic_cast<const R*>(m) != nullptr;
}

}  // namespace cloudfall
