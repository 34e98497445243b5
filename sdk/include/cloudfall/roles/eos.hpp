// Role: equation of state. Temperature is a state variable; u(T, rho) may be non-linear (molecular gas).
//
// Besides P, c_s and T, the EOS is the run's one source of the gas composition: other modules (the
// cooling's n_tot = rho X / m_H and its n(H) = y n_tot, n(H2) = (1 - y) n_tot / 2) ask it through
// the composition queries below instead of keeping their own copy of X and Y or inverting mu.
// Every EOS answers them; an EOS without dissociation reports molecular hydrogen (y = 0).
#pragma once

#include "cloudfall/module.hpp"
#include "cloudfall/params.hpp"

namespace cloudfall {

class CLOUDFALL_API Eos : public Module {
 public:
  static constexpr const char* role = "eos";
  static RoleInfo role_info() {
    return {role, role, "eos", "equation of state: P, c_s and T from rho and u", false, 1, {Stage::Eos},
            &is_role_instance<Eos>};
  }
  ~Eos() override;
  // Which instant: an evaluation happens at t = 0 and at the predicted midpoint of every step
  // (the predictor-corrector's), whose state the stats.csv row of that step reports (energies,
  // rho_max, T range); s.time() is the start of the step during it, the row's `time` its end.
  void run_stage(Stage st, State& s) override;
  // False when u is not evolved but follows T (isothermal gas).
  virtual bool evolves_energy() const { return true; }
  // Set u from the initial T where u is NaN (or T from u where u was given); rho is known.
  virtual void initialise(State& s) = 0;
  // P, c_s and T of every gas particle from rho and u (OpenMP inside); Stage::Eos of each evaluation.
  virtual void update(State& s) = 0;
  // Specific energy (code units) of gas at T [K] and density rho (code units), and the inverse.
  virtual double u_of_T(double T, double rho) const = 0;
  virtual double T_of_u(double u, double rho) const = 0;

  // --- composition queries (thread-safe, cheap: callable per particle inside a plugin's loop) ---
  // Mean molecular weight mu (in units of m_H) at (T [K], rho [code units]); for a H/H2/He gas
  // 1/mu = X (1 + y)/2 + Y/4 (ML91 eq. 3.12), an EOS may also fix mu by a parameter.
  virtual double mean_molecular_weight(double T, double rho) const = 0;
  // Hydrogen and helium mass fractions X and Y (ML91 sec. 3), constant over a run, 0 <= X, Y and
  // X + Y <= 1 (the rest is metals, which carry no heat).
  virtual double hydrogen_fraction() const = 0;
  virtual double helium_fraction() const = 0;
  // y(rho, T) = rho(H) / (rho X): the fraction of the hydrogen mass in atoms (ML91 eqs. 3.2-3.4),
  // in [0, 1]; 0 for fully molecular gas. Arguments as for mean_molecular_weight: T [K], rho [code].
  virtual double atomic_fraction(double T, double rho) const = 0;
};

// For an EOS without chemistry of its own (molecular hydrogen, y = 0): its X and Y parameters, for
// the composition queries (the cooling's n_tot).
inline void declare_fixed_composition(ParamSpec& s) {
  s.optional<double>("hydrogen_fraction", 0.75,
                     "hydrogen mass fraction X, all molecular (y = 0), for the composition queries (cooling's n_tot)")
      .range(0.0, 1.0);
  s.optional<double>("helium_fraction", 0.25, "helium mass fraction Y for the composition queries; X + Y <= 1")
      .range(0.0, 1.0);
}

// Y, after checking X + Y <= 1 (a located error at helium_fraction otherwise).
inline double fixed_helium_fraction(const Params& p) {
  const double X = p.get<double>("hydrogen_fraction"), Y = p.get<double>("helium_fraction");
  if (X + Y > 1.0 + 1e-12) p.error("helium_fraction", "hydrogen_fraction + helium_fraction exceeds 1");
  return Y;
}

}  // namespace cloudfall
