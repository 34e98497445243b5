// The `bbp95` sinks module (libcf_sinks_bbp95.so): sink particles after Bate, Bonnell & Price
// (1995), created when the creation checks of sink_physics.hpp pass, accreting bound gas inside
// their accretion radius, optionally merging (README.md).
#pragma once

#include <cloudfall/params.hpp>
#include <cloudfall/roles/sinks.hpp>

#include <cstdint>

namespace cloudfall::plugins {

class Bbp95Sinks final : public Sinks {
 public:
  static ParamSpec describe();
  Bbp95Sinks(const Params& p, const RunContext& ctx);

  void declare_fields(Particles& p) override;
  void setup(State& s) override;
  void update(State& s, SinkUpdate& out) override;
  double dt_limit(const State& s) const override;
  void dt_limits(const State& s, ParticleType t, double* limit) const override;
  bool supports_individual_steps() const override { return true; }
  bool supports_distributed() const override { return true; }
  void finish(State& s) override;
  void save_state(ModuleState& st) const override;
  void restore_state(const ModuleState& st) override;

 private:
  void accrete(State& s, SinkUpdate& out, std::vector<std::uint8_t>& gone, std::vector<double>& gained);
  void merge(State& s, SinkUpdate& out, std::vector<double>& gained);
  void create(State& s, std::vector<std::uint8_t>& gone, SinkUpdate& out);
  // The orbit criterion of sink i against every other sink.
  double orbit_dt(const ParticleSet& q, std::size_t i) const;

  UnitSystem units_;
  double rho_threshold_;  // code units
  double r_acc_, softening_, r_exclusion_, r_merge_;
  long long min_members_;
  double dt_orbit_;
  FieldHandle f_radius_, f_formed_, f_spin_, f_accreted_, f_rate_, f_synced_;
  MetricHandle m_count_, m_mass_, m_formed_, m_accreted_;
  // Carried between updates (checkpoints).
  long long next_id_ = -1;
  double last_time_ = 0;
  long long formed_ = 0, accreted_ = 0, merged_ = 0;
  long long rejected_[7] = {0, 0, 0, 0, 0, 0, 0};  // by sinks::Verdict
};

}  // namespace cloudfall::plugins
