// The predictor-corrector of ML91 sec. 5 (Anzer, Boerner & Monaghan 1987), as written out in
// physics.md sec. 3: for position-dependent forces it is drift-kick-drift leapfrog, second order,
// time-reversible and exactly momentum-conserving with pairwise forces.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/integrator.hpp>

#include <array>
#include <type_traits>
#include <utility>
#include <vector>

namespace cloudfall::plugins {

class PredictorCorrector final : public Integrator {
 public:
  static ParamSpec describe() {
    ParamSpec s("predictor_corrector",
                "predictor-corrector of ML91 sec. 5 (drift-kick-drift), midpoint derivatives, implicit energy");
    s.optional<double>("courant", 1.0,
                       "safety factor on the smallest of the modules' time-step limits (the modules hold their own Courant numbers)")
        .min_exclusive(0.0)
        .max(10.0);
    return s;
  }

  PredictorCorrector(const Params& p, const RunContext&) : scale_(p.get<double>("courant")) {}

  void step(State& s, Driver& d, double dt) override {
    Particles& p = s.particles;
    const std::size_t n = p.size();
    resize(n);
    const double h = 0.5 * dt;
    s.u_start.resize(n);
    const bool energy = d.evolves_energy();
    // predict: r1/2 = r + dt/2 v, v1/2 = v + dt/2 a, u1/2 = u + dt/2 du/dt
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      v0x_[i] = p.vx[i], v0y_[i] = p.vy[i], v0z_[i] = p.vz[i];
      s.u_start[i] = p.u[i];
      p.x[i] += h * p.vx[i];
      p.y[i] += h * p.vy[i];
      p.z[i] += h * p.vz[i];
      p.vx[i] += h * p.ax[i];
      p.vy[i] += h * p.ay[i];
      p.vz[i] += h * p.az[i];
      if (energy) p.u[i] += h * p.dudt[i];
    }
    d.after_drift(s);
    // evaluate at the midpoint
    d.evaluate(s);
    // energy: the implicit solve of eq. 5.1 (cooling) or u1 = u0 + dt (du/dt)1/2
    d.energy_update(s, dt);
    // correct: v1 = v0 + dt a1/2, r1 = r1/2 + dt/2 v1 (= r0 + dt/2 (v0 + v1))
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      xm_[i] = p.x[i], ym_[i] = p.y[i], zm_[i] = p.z[i];
      p.vx[i] = v0x_[i] + dt * p.ax[i];
      p.vy[i] = v0y_[i] + dt * p.ay[i];
      p.vz[i] = v0z_[i] + dt * p.az[i];
      p.x[i] += h * p.vx[i];
      p.y[i] += h * p.vy[i];
      p.z[i] += h * p.vz[i];
      vmx_[i] = 0.5 * (v0x_[i] + p.vx[i]);
      vmy_[i] = 0.5 * (v0y_[i] + p.vy[i]);
      vmz_[i] = 0.5 * (v0z_[i] + p.vz[i]);
      um_[i] = 0.5 * (s.u_start[i] + p.u[i]);  // ML91 sec. 5: the midpoint energy 0.5 [u(T1) + u(T0)]
    }
    d.after_drift(s);
  }

  // The midpoint of the step: the positions at which phi was evaluated, with the mean velocity
  // and energy of the step (physics.md sec. 3, "one consistent state").
  DiagnosticView diagnostic_view() const override {
    if (xm_.empty()) return {};
    DiagnosticView v;
    v.x = xm_.data(), v.y = ym_.data(), v.z = zm_.data();
    v.vx = vmx_.data(), v.vy = vmy_.data(), v.vz = vmz_.data();
    v.u = um_.data();
    v.step_fraction = 0.5;
    return v;
  }

  double dt_factor() const override { return scale_; }

  // Checkpoints: the midpoint arrays behind diagnostic_view(), which the stats.csv row and the
  // progress line of the step just taken read (empty before the first step). v0x_, v0y_, v0z_ are
  // scratch, overwritten at the start of every step before they are read: not saved.
  void save_state(ModuleState& st) const override {
    for (const auto& [key, v] : midpoint_arrays(*this)) st.put(key, *v);
  }
  void restore_state(const ModuleState& st) override {
    for (const auto& [key, v] : midpoint_arrays(*this)) *v = st.reals(key);
  }

 private:
  void resize(std::size_t n) {
    for (auto* v : {&v0x_, &v0y_, &v0z_, &xm_, &ym_, &zm_, &vmx_, &vmy_, &vmz_, &um_}) v->resize(n);
  }
  template <class Self>  // Self: PredictorCorrector or const PredictorCorrector
  using MidpointArrays = std::array<
      std::pair<const char*, std::conditional_t<std::is_const_v<Self>, const std::vector<double>*, std::vector<double>*>>,
      7>;
  template <class Self>
  static MidpointArrays<Self> midpoint_arrays(Self& self) {
    return MidpointArrays<Self>{{{"midpoint_x", &self.xm_},
                                 {"midpoint_y", &self.ym_},
                                 {"midpoint_z", &self.zm_},
                                 {"mean_vx", &self.vmx_},
                                 {"mean_vy", &self.vmy_},
                                 {"mean_vz", &self.vmz_},
                                 {"mean_u", &self.um_}}};
  }
  double scale_;
  std::vector<double> v0x_, v0y_, v0z_, xm_, ym_, zm_, vmx_, vmy_, vmz_, um_;
};

}  // namespace cloudfall::plugins

CLOUDFALL_PLUGIN(cloudfall::plugins::PredictorCorrector, "predictor_corrector", "1.0.0")
