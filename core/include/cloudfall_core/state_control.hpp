// The core's write access to State's bookkeeping (time, step, dt, e_rad, output folder), which
// modules only read. Tests that drive a run by hand use it as the scheduler does.
#pragma once

#include <string>

#include "cloudfall/state.hpp"

namespace cloudfall::core {

class StateControl {
 public:
  static void set_time(State& s, double t) { s.time_ = t; }
  static void set_dt(State& s, double dt) { s.dt_ = dt; }
  static void set_step(State& s, long long n) { s.step_ = n; }
  // After a step of dt: time and step advance.
  static void advance(State& s, double dt) {
    s.time_ += dt;
    ++s.step_;
  }
  // The net energy lost in the step just taken (radiated minus heated).
  static void add_radiated(State& s, double e) {
    s.e_rad_ += e;
    s.e_rad_last_step_ = e;
  }
  static void set_radiated(State& s, double total, double last_step) {
    s.e_rad_ = total;
    s.e_rad_last_step_ = last_step;
  }
  static void set_output_dir(State& s, std::string dir) { s.output_dir_ = std::move(dir); }
  static void set_active(State& s, const ActiveSet& a) { s.active_ = a; }
};

}  // namespace cloudfall::core
