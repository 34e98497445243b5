// Role: the time integrator. It calls the core's stages in its own order.
#pragma once

#include "cloudfall/module.hpp"

namespace cloudfall {

// The stages the core offers an integrator, each a handful of virtual calls per step.
class CLOUDFALL_API Driver {
 public:
  virtual ~Driver();
  // Derivatives at the current positions/velocities/energies: clears a, dudt and phi of every
  // type, then the evaluation stages (role.hpp: density, EOS, hydro forces, gravity, heating
  // sources). Afterwards a, dudt, rho, P, cs, T, phi belong to this state.
  virtual void evaluate(State& s) = 0;
  // The energy update over dt from u_start (u of every gas particle at the start of the step, an
  // array the integrator keeps): the cooling module's implicit solve if any, else
  // u = u_start + dt * dudt. Does nothing when the EOS does not evolve u.
  virtual void energy_update(State& s, const double* u_start, double dt) = 0;
  // Individual time steps: energy_update for the active gas particles of s.active(), particle i
  // over dt[i] from u_start[i], with particles.dudt its rate averaged over its step.
  virtual void energy_update(State& s, const double* u_start, const double* dt) = 0;
  // After positions moved: wrap periodic coordinates.
  virtual void after_drift(State& s) = 0;
  // False when u is not evolved (isothermal EOS, or no EOS).
  virtual bool evolves_energy() const = 0;
};

// A consistent instant for the energies and momenta of stats.csv (docs/physics/integration.md §4): positions,
// velocities and energies that belong with the potential in particles.phi. Null pointers mean the
// particle arrays themselves.
struct CLOUDFALL_API DiagnosticView {
  struct Set {
    const double *x = nullptr, *y = nullptr, *z = nullptr;
    const double *vx = nullptr, *vy = nullptr, *vz = nullptr;
  };
  // The gas (and its u), and the other particle types by type number (index 0 unused).
  const double *x = nullptr, *y = nullptr, *z = nullptr;
  const double *vx = nullptr, *vy = nullptr, *vz = nullptr;
  const double* u = nullptr;
  Set other[particle_type_count];
  // Where the instant lies within the step just taken (1 = its end, 0.5 = its midpoint), so that the
  // radiated energy of the same instant, e_rad - (1 - step_fraction) * e_rad_last_step, pairs with it.
  double step_fraction = 1.0;
};

class CLOUDFALL_API Integrator : public Module {
 public:
  static constexpr const char* role = "integrator";
  static RoleInfo role_info() {
    return {role, role, "integrator", "the time-step scheme: calls the core's stages in its own order", false, 1,
            {}, &is_role_instance<Integrator>};
  }
  ~Integrator() override;
  // Which instant: step() runs the whole step; the stats.csv row written after it takes its
  // energies and momenta from diagnostic_view() (the midpoint, for the predictor-corrector) and its
  // `time` from the end of the step.
  // Advance every particle of every type (particles.massive_sets()) by dt. On entry the
  // derivatives (a, dudt) of the current state are known. On exit time is not yet advanced (the
  // core adds dt); diagnostic_view() describes a consistent instant of the step just taken.
  virtual void step(State& s, Driver& d, double dt) = 0;
  virtual DiagnosticView diagnostic_view() const { return {}; }
  // Safety factor applied to the smallest of the modules' time-step limits (1: use them as they are).
  virtual double dt_factor() const { return 1.0; }

  // Individual time steps (run.timesteps: individual; docs/timesteps.md), for an integrator that
  // says supports_individual_steps(). The core keeps the bins and calls, per sub-step:
  // open_steps (the particles of s.active() begin a step of ActiveSet::Type::dt[i]; their a and
  // dudt are those of the evaluation at its start), drift (every particle of every type by dt:
  // positions, and the velocities and energies predicted to the new time), the evaluation of the
  // particles whose step ends there (s.active()), close_steps (those particles end their step),
  // and shorten_step for each particle the limiter wakes. After close_steps an active particle's
  // x, v and u are those at the end of its step; at a full synchronisation every particle's are.
  virtual void open_steps(State& s, Driver& d);
  virtual void drift(State& s, Driver& d, double dt);
  virtual void close_steps(State& s, Driver& d);
  // The limiter shortened the step of particle i of type t, begun `elapsed` ago, from dt_old to
  // dt_new (its start unchanged; dt_new > elapsed).
  virtual void shorten_step(State& s, ParticleType t, std::size_t i, double dt_old, double dt_new, double elapsed);
};

}  // namespace cloudfall
