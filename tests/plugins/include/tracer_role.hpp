// A role that the core does not know: defined here, by a test, to show that a new role is one
// header plus register_role (issue 9 item 1). Its modules run after every step.
#pragma once

#include <cloudfall/module.hpp>

namespace cloudfall::fixtures {

class CLOUDFALL_API Tracer : public Module {
 public:
  static constexpr const char* role = "tracer";
  static RoleInfo role_info() {
    return {role, role, "tracer", "test fixture: traces the run after each step", true, 0, {Stage::AfterStep},
            &is_role_instance<Tracer>};
  }
  ~Tracer() override = default;
  virtual void trace(State& s) = 0;
  void run_stage(Stage st, State& s) override {
    if (st == Stage::AfterStep) trace(s);
  }
};

}  // namespace cloudfall::fixtures
