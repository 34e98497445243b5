// Example plugin: the gravity of a fixed point mass (Plummer-softened) at a given position.
// It shows everything a plugin needs: a role class, declared parameters (one defaulting to another
// module's value), OpenMP over the particle arrays, a registered per-particle field reached through
// its handle, a time-step limit, a metric in stats.csv, the state it keeps between steps (for
// checkpoints), and the registration macro.
#include <cloudfall/plugin.hpp>
#include <cloudfall/roles/gravity.hpp>

#include <cmath>
#include <limits>

namespace example {

class PointMass final : public cloudfall::Gravity {
 public:
  // The parameters: name, default, doc, then constraints. `cloudfall describe point_mass` prints them.
  static cloudfall::ParamSpec describe() {
    cloudfall::ParamSpec s("point_mass", "gravity of a fixed, Plummer-softened point mass (SDK example)");
    s.optional<double>("mass", 1.0, "the point's mass (code units)").min(0.0);
    s.optional<double>("softening", 0.05, "Plummer softening length (code units)").min_exclusive(0.0);
    s.optional<cloudfall::Vec3>("position", cloudfall::Vec3(0, 0, 0), "where the mass sits (code units)");
    // Defaults to the hydro module's force_factor when the run has one (the same kind of criterion).
    s.optional<double>("dt_factor", 0.1, "time step = dt_factor * (softening / max |a|)^(1/2)")
        .min_exclusive(0.0)
        .fallback("hydro.force_factor");
    return s;
  }

  PointMass(const cloudfall::Params& p, const cloudfall::RunContext&)
      : mass_(p.get<double>("mass")),
        eps2_(std::pow(p.get<double>("softening"), 2)),
        centre_(p.get<cloudfall::Vec3>("position")),
        factor_(p.get<double>("dt_factor")) {}

  // A field of its own, written to snapshots as /PartType0/PointMassPotential; keep the handle.
  void declare_fields(cloudfall::Particles& p) override {
    potential_field_ = p.declare({"PointMassPotential", 1, "code_specific_energy",
                                  "the point mass's part of the potential", true});
  }

  void setup(cloudfall::State& s) override { a_max_metric_ = s.declare_metric("point_mass.a_max", "largest |a| it exerts"); }

  // Adds to the acceleration and writes the potential (code units, G = 1).
  void accelerations(cloudfall::State& s) override {
    cloudfall::Particles& p = s.particles;
    const long n = static_cast<long>(p.size());
    double* own_phi = p.data(potential_field_);
    double amax = 0;
#pragma omp parallel for reduction(max : amax)
    for (long i = 0; i < n; ++i) {
      const double dx = p.x[i] - centre_.x(), dy = p.y[i] - centre_.y(), dz = p.z[i] - centre_.z();
      const double r2 = dx * dx + dy * dy + dz * dz + eps2_;
      const double inv_r = 1.0 / std::sqrt(r2);
      const double f = mass_ * inv_r * inv_r * inv_r;
      p.ax[i] -= f * dx;
      p.ay[i] -= f * dy;
      p.az[i] -= f * dz;
      own_phi[i] = -mass_ * inv_r;
      p.phi[i] += own_phi[i];
      amax = std::max(amax, f * std::sqrt(r2 - eps2_));
    }
    a_max_ = amax;
    s.set_metric(a_max_metric_, amax);
  }

  double dt_limit(const cloudfall::State&) const override {
    if (!(a_max_ > 0)) return std::numeric_limits<double>::infinity();
    return factor_ * std::sqrt(std::sqrt(eps2_) / a_max_);
  }

  // What the module carries from one step to the next, for checkpoints: the next step's limit
  // depends on the last |a|, so a resumed run needs it to continue bit-identically.
  void save_state(cloudfall::ModuleState& record) const override { record.put("a_max", a_max_); }
  void restore_state(const cloudfall::ModuleState& record) override { a_max_ = record.real("a_max"); }

 private:
  cloudfall::MetricHandle a_max_metric_;
  cloudfall::FieldHandle potential_field_;
  double mass_, eps2_;
  cloudfall::Vec3 centre_;
  double factor_;
  double a_max_ = 0;
};

}  // namespace example

// Exports the stamp and the registration function: name "point_mass", version "1.0.0".
CLOUDFALL_PLUGIN(example::PointMass, "point_mass", "1.0.0")
