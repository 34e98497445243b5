// The `sph` hydro module: ML91 sec. 2 (docs/physics/sph.md), built on the core's CellList.
#include <cloudfall/comm.hpp>
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/hydro.hpp>
#include <sstream>

#include "distributed_sph.hpp"
#include "solver.hpp"

namespace cloudfall::plugins {

class SphHydro final : public Hydro {
 public:
  static ParamSpec describe() {
    ParamSpec s("sph", "smoothed particle hydrodynamics of Monaghan & Lattanzio (1991) sec. 2");
    s.optional<std::string>("smoothing", "global",
                            "global: one h for all, reset every step to the target median neighbour count "
                            "(the paper); adaptive: h_i = eta (m_i/rho_i)^(1/d) with grad-h terms")
        .choices({"global", "adaptive"});
    s.optional<long long>("neighbours", 50,
                          "target neighbour count within 2h, self included (median in global mode)")
        .range(2, 10000);
    s.optional<double>("alpha", 1.0, "linear artificial-viscosity coefficient alpha (eq. 2.4)").min(0.0);
    s.optional<double>("beta", 2.0, "quadratic artificial-viscosity coefficient beta (eq. 2.4)").min(0.0);
    s.optional<double>("eta2", 0.01, "eta^2 / h^2 in mu_ij and the conduction term (eq. 2.5)")
        .min_exclusive(0.0);
    s.optional<double>("conduction", 0.25,
                       "thermal-conduction coefficient g of eq. 2.10 (0 = off; 0.5 above Mach 10)")
        .min(0.0);
    s.optional<double>("courant", 0.3, "Courant coefficient with viscosity (Monaghan 1989)")
        .min_exclusive(0.0)
        .max(1.0);
    s.optional<double>("force_factor", 0.25, "coefficient of the force criterion (h/|a|)^(1/2)")
        .min_exclusive(0.0)
        .max(1.0);
    s.optional<long long>("dimensions", 3, "number of spatial dimensions (kernel normalisation, axes used)")
        .range(1, 3);
    s.optional<double>("h_tolerance", 1e-6, "adaptive mode: relative change of h_i that ends its iteration")
        .min_exclusive(0.0)
        .max(0.1);
    return s;
  }

  SphHydro(const Params& p, const RunContext&) : solver_(settings_from(p)), distributed_(solver_) {}

  void setup(State& s) override {
    metrics_.h = s.declare_metric("sph.h", "smoothing length (global h, or median h_i in adaptive mode), code units");
    metrics_.median = s.declare_metric("sph.neighbours_median", "median neighbour count within 2h (self included)");
    metrics_.min = s.declare_metric("sph.neighbours_min", "fewest neighbours of any particle");
    metrics_.max = s.declare_metric("sph.neighbours_max", "most neighbours of any particle");
    if (solver_.settings().smoothing == sph::Smoothing::Adaptive)
      metrics_.unconverged = s.declare_metric("sph.h_unconverged", "particles whose h iteration did not converge");
  }

  void density(State& s) override {
    if (world().distributed()) {
      distributed_.density(s);
      halo_sum_ += static_cast<double>(distributed_.halo_size());
      own_sum_ += static_cast<double>(s.particles.size());
      ++halo_evaluations_;
    } else {
      solver_.density(s);
    }
    const sph::DensityReport& r = solver_.report();
    s.set_metric(metrics_.h, r.h);
    s.set_metric(metrics_.median, r.neighbours_median);
    s.set_metric(metrics_.min, r.neighbours_min);
    s.set_metric(metrics_.max, r.neighbours_max);
    if (solver_.settings().smoothing == sph::Smoothing::Adaptive) {
      s.set_metric(metrics_.unconverged, static_cast<double>(r.unconverged));
      if (r.unconverged > 0 && s.log) {
        std::ostringstream msg;
        msg << "sph: " << r.unconverged << " smoothing lengths did not converge in "
            << solver_.settings().h_max_iterations << " iterations";
        s.log->warn(msg.str());
      }
    }
  }

  // Several ranks: the size of rank 0's halo (docs/mpi.md, benchmarks).
  void finish(State& s) override {
    if (halo_evaluations_ == 0 || !s.log) return;
    std::ostringstream msg;
    msg << "sph: rank 0's halo held " << halo_sum_ / static_cast<double>(halo_evaluations_)
        << " particles of the other ranks per evaluation on average, " << 100.0 * halo_sum_ / own_sum_
        << "% of its own gas";
    s.log->info(msg.str());
  }

  void forces(State& s) override {
    if (world().distributed())
      distributed_.forces(s);
    else
      solver_.forces(s);
  }
  // On several ranks (distributed_sph.hpp), global and adaptive smoothing.
  bool supports_distributed() const override { return true; }
  double dt_limit(const State& s) const override { return solver_.dt_limit(s); }
  // Individual time steps (active_set.hpp): density and forces for the active gas particles only,
  // the limiter in forces, the Courant and force criteria per particle.
  bool supports_individual_steps() const override { return true; }
  void dt_limits(const State& s, ParticleType t, double* limit) const override {
    if (t == ParticleType::Gas) solver_.dt_limits(s, limit);
  }

  void particles_removed(State&, ParticleType t, const std::vector<std::size_t>& kept) override {
    if (t != ParticleType::Gas) return;
    if (world().distributed())
      distributed_.particles_removed(kept);  // the solver's own arrays are the extended set's
    else
      solver_.particles_removed(kept);
  }

  // Checkpoints (solver.hpp restore_carried). The cell list and the sorted arrays are rebuilt by
  // every density() from the positions alone: not saved. Adaptive h_i live in particles.h.
  // Several ranks: the per-particle arrays are DistributedSph's, in this rank's order.
  void save_state(ModuleState& st) const override {
    const bool distributed = world().distributed();
    st.put("h_global", solver_.global_h());
    // Per particle (put_particles): they follow their particles to another rank count on resume.
    st.put_particles("mu_max", ParticleType::Gas, distributed ? distributed_.mu_max() : solver_.last_mu_max());
    if (distributed ? distributed_.individual() : solver_.individual()) {
      st.put_particles("omega", ParticleType::Gas, distributed ? distributed_.omega() : solver_.omega_by_particle());
      st.put_particles("neighbour_count", ParticleType::Gas,
                       distributed ? distributed_.neighbour_count() : solver_.count_by_particle());
      const auto mine = distributed_.prediction_of();
      const std::vector<const std::vector<double>*> arrays =
          distributed ? std::vector<const std::vector<double>*>(mine.begin(), mine.end()) : solver_.prediction_arrays();
      for (std::size_t k = 0; k < arrays.size(); ++k) st.put_particles(kPredictionNames[k], ParticleType::Gas, *arrays[k]);
    }
  }
  void restore_state(const ModuleState& st) override {
    const bool distributed = world().distributed();
    if (distributed) {
      distributed_.mu_max() = st.reals("mu_max");
      distributed_.omega() = st.has("omega") ? st.reals("omega") : std::vector<double>{};
      distributed_.neighbour_count() = st.has("neighbour_count") ? st.reals("neighbour_count") : std::vector<double>{};
      if (distributed_.omega().size() != distributed_.neighbour_count().size()) distributed_.omega().clear();
    }
    solver_.restore_carried(st.real("h_global"), st.reals("mu_max"));
    if (!distributed && st.has("neighbour_count"))
      solver_.restore_per_particle(st.has("omega") ? st.reals("omega") : std::vector<double>{}, st.reals("neighbour_count"));
    const auto arrays = prediction_arrays(distributed);
    for (std::size_t k = 0; k < arrays.size(); ++k)
      *arrays[k] = st.has(kPredictionNames[k]) ? st.reals(kPredictionNames[k]) : std::vector<double>{};
  }

 private:
  static sph::Settings settings_from(const Params& p) {
    sph::Settings s;
    s.smoothing = p.get<std::string>("smoothing") == "adaptive" ? sph::Smoothing::Adaptive : sph::Smoothing::Global;
    s.neighbours = static_cast<double>(p.get<long long>("neighbours"));
    s.alpha = p.get<double>("alpha");
    s.beta = p.get<double>("beta");
    s.eta2 = p.get<double>("eta2");
    s.conduction = p.get<double>("conduction");
    s.courant = p.get<double>("courant");
    s.force_factor = p.get<double>("force_factor");
    s.dimensions = static_cast<int>(p.get<long long>("dimensions"));
    s.h_tolerance = p.get<double>("h_tolerance");
    return s;
  }

  static constexpr const char* kPredictionNames[] = {"rho_last", "h_last", "t_last", "drho_dt"};
  std::vector<std::vector<double>*> prediction_arrays(bool distributed) {
    if (!distributed) return solver_.prediction_arrays();
    const auto a = distributed_.prediction();
    return {a.begin(), a.end()};
  }

  sph::Solver solver_;
  sph::DistributedSph distributed_;
  double halo_sum_ = 0, own_sum_ = 0;  // several ranks: rank 0's halo and own gas, summed over evaluations
  long long halo_evaluations_ = 0;
  struct {
    MetricHandle h, median, min, max, unconverged;
  } metrics_;
};

}  // namespace cloudfall::plugins

CLOUDFALL_PLUGIN(cloudfall::plugins::SphHydro, "sph", "1.0.0")
