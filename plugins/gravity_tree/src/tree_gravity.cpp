#include "tree_gravity.hpp"

#include <cloudfall/comm.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

namespace cloudfall::plugins {

using tree_gravity::Softening;

ParamSpec TreeGravity::describe() {
  ParamSpec s("tree", "Barnes-Hut tree self-gravity with quadrupole moments, cubic-spline softened (Price & Monaghan "
                      "2007), O(N log N)");
  s.optional<double>("softening", 0.01,
                     "softening length eps (kernel support 2 eps; Newtonian beyond) of the gas (other particle types, "
                     "e.g. sinks: their own h, pairs at (eps_i + eps_j)/2; h = 0: this length); adaptive: eps_i = h_i "
                     "with the Price & Monaghan (2007) correction terms (other particle types: their own h). Default: "
                     "adaptive when hydro.smoothing is adaptive, else 0.01")
      .unit("code")
      .min_exclusive(0.0)
      .or_words({"adaptive"})
      .fallback_when("hydro.smoothing", "adaptive", ParamValue(std::string("adaptive")));
  s.optional<double>("opening_angle", 0.35,
                     "theta of the geometric criterion (opening: geometric, and the first evaluation with opening: "
                     "relative): a node acts as a multipole when b_max < theta d (b_max: its centre of mass to its "
                     "farthest corner; d: centre of mass to the group's box); 0: every pair exact. The default 0.35 gives a "
                     "median force error ~2e-4 and a 99th percentile ~1e-3 (docs/benchmarks.md)")
      .range(0.0, 1.0);
  s.optional<std::string>("opening", "geometric",
                          "geometric: b_max < opening_angle d (positions only); relative: GADGET's criterion G M b_max^2 / "
                          "d^4 <= force_accuracy |a_old| with b_max < d, |a_old| the group's smallest acceleration of the "
                          "last evaluation (the first evaluation, and the first after a change of the particle count, is "
                          "geometric). docs/benchmarks.md measures both: at the same accuracy goal the relative one does "
                          "1.6-3.3x fewer interactions on round and centrally condensed clouds and 1.5x more on a thin "
                          "disk, with larger force errors (the Evrard collapse conserves energy to 4.4e-4 instead of 1.1e-4)")
      .choices({"geometric", "relative"});
  s.optional<double>("force_accuracy", 0.004,
                     "alpha of the relative criterion; the default gives a median force error ~4e-4 on a uniform "
                     "sphere and ~1.4e-4 on a Maclaurin disk at N = 32k (docs/benchmarks.md)")
      .min_exclusive(0.0)
      .max(0.1);
  s.only_with("force_accuracy", "opening", "relative");
  s.optional<long long>("group_size", 64, "most particles in a group (one tree walk per group)").range(1, 4096);
  declare_gravity_time_step(s, "the particle's softening length (gas: softening, or h in adaptive mode; other types: h)");
  return s;
}

TreeGravity::TreeGravity(const Params& p, const RunContext&) : dt_accuracy_(p.get<double>("dt_accuracy")) {
  const std::string word = p.word("softening");
  options_.softening = word == "adaptive" ? Softening::Adaptive : Softening::Fixed;
  if (options_.softening == Softening::Fixed) options_.eps_fixed = p.get<double>("softening");
  options_.theta = p.get<double>("opening_angle");
  options_.group_size = static_cast<int>(p.get<long long>("group_size"));
  relative_ = p.get<std::string>("opening") == "relative";
  if (relative_) options_.alpha = p.get<double>("force_accuracy");
  options_.G = 1.0;  // code units (docs/physics/initial_conditions.md §1)
}

void TreeGravity::setup(State& state) {
  seconds_metric_ = state.declare_metric("gravity.tree_seconds", "wall time of the last tree-gravity evaluation [s]");
  interactions_metric_ = state.declare_metric(
      "gravity.tree_interactions", "multipole and pair interactions per particle in the last tree-gravity evaluation");
  dt_metric_ = state.declare_metric(gravity_dt_metric, gravity_dt_metric_doc);
}

void TreeGravity::accelerations(State& s) {
  const auto t0 = std::chrono::steady_clock::now();
  Particles& p = s.particles;
  massive_.gather(p);  // every massive particle of every type (gas only: the gas arrays themselves)
  const std::size_t n = massive_.n;
  gx_.resize(n);
  gy_.resize(n);
  gz_.resize(n);
  phi_.resize(n);
  const bool adaptive = options_.softening == Softening::Adaptive;
  tree_gravity::Sources in;
  in.x = massive_.x;
  in.y = massive_.y;
  in.z = massive_.z;
  in.m = massive_.m;
  in.n = n;
  in.n_gas = massive_.n_gas;
  eps_.resize(n);
  // ε_i of the other types (sinks): their own h (type_softening.hpp; h = 0 takes `softening` when it
  // is a length). With a fixed length and every other particle's equal to it (a gas-only run) the
  // one-ε loop runs, bit for bit as before; otherwise each particle has its own length.
  const std::size_t n_gas = massive_.n_gas;
  const gravity_active::TypeSoftening others = gravity_active::type_softening(
      massive_, n_gas, n, adaptive ? 0.0 : options_.eps_fixed, adaptive ? "tree (softening: adaptive)" : "tree",
      eps_.data() + n_gas);
  if (others.defaulted && !warned_defaulted_ && s.log) {
    s.log->warn(gravity_active::defaulted_softening_message(massive_, n_gas, n, "tree",
                                                            "softening = " + std::to_string(options_.eps_fixed)));
    warned_defaulted_ = true;
  }
  tree_gravity::WalkOptions opt = options_;
  const bool per_particle = adaptive || !others.uniform;
  if (adaptive) {
    for (std::size_t i = 0; i < n_gas; ++i) {
      if (!(massive_.h[i] > 0))
        throw Error("gravity tree: softening: adaptive needs h > 0, a gas particle has h = " +
                    std::to_string(massive_.h[i]) +
                    " (adaptive softening needs a hydro module with smoothing: adaptive that sets h and rho; "
                    "otherwise give softening a length)");
      eps_[i] = massive_.h[i];
    }
  } else if (per_particle) {
    opt.softening = Softening::PerParticle;
    std::fill(eps_.begin(), eps_.begin() + static_cast<std::ptrdiff_t>(n_gas), options_.eps_fixed);
  }
  if (per_particle) in.eps = eps_.data();
  if (adaptive) {
    in.rho = p.rho.data();
    // One h for every gas particle is the mark of a global-h hydro, whose h does not follow
    // h = eta (m/rho)^(1/3): the correction terms (which assume it) are then wrong. Said once.
    if (!warned_global_h_ && massive_.n_gas > 1 && s.log) {
      bool all_equal = true;
      for (std::size_t i = 1; i < massive_.n_gas && all_equal; ++i) all_equal = massive_.h[i] == massive_.h[0];
      if (all_equal) {
        s.log->warn("gravity tree: softening: adaptive, but every gas particle has the same h (" +
                    std::to_string(massive_.h[0]) +
                    "): a global-h hydro? The Price & Monaghan correction terms assume h_i = eta (m_i/rho_i)^(1/3) "
                    "(hydro.smoothing: adaptive) and do not apply to it; give gravity.softening a length instead");
        warned_global_h_ = true;
      }
    }
  }
  active_.gather(s);  // individual time steps: the active particles only
  if (world().distributed()) {
    walk_distributed(s, in, opt, adaptive);
  } else {
  opt.a_old = relative_ && a_old_.size() == n ? a_old_.data() : nullptr;  // none yet (or the set changed): geometric
  solver_.compute(in, opt, gx_.data(), gy_.data(), gz_.data(), phi_.data(), active_.mask());
  if (relative_) {
    auto magnitude = [&](std::size_t i) { a_old_[i] = std::sqrt(gx_[i] * gx_[i] + gy_[i] * gy_[i] + gz_[i] * gz_[i]); };
    if (active_.all() || a_old_.size() != n) {
      a_old_.resize(n);  // (after a change of the count, the inactive entries are refreshed at their next evaluation)
      for (std::size_t i = 0; i < n; ++i) magnitude(i);
    } else {
      for (std::uint32_t i : active_.index()) magnitude(i);
    }
  }
  }
  active_.add_gravity(massive_, p, gx_.data(), gy_.data(), gz_.data(), phi_.data());
  // The time step of gravity_time_step.hpp over every massive particle, from this evaluation's
  // gravitational accelerations, with ε_i the particle's own softening length (docs/physics/gravity.md §4).
  // Individual time steps: each particle's value from its own last evaluation.
  steps_.record(s, active_, gx_.data(), gy_.data(), gz_.data(), per_particle ? eps_.data() : nullptr,
                options_.eps_fixed);
  if (active_.all())
    dt_limit_ = gravity_time_step(dt_accuracy_, max_acceleration_over_softening(n, gx_.data(), gy_.data(), gz_.data(),
                                                                                per_particle ? eps_.data() : nullptr,
                                                                                options_.eps_fixed));
  else
    dt_limit_ = steps_.dt_limit(dt_accuracy_);
  dt_limit_ = world().min(dt_limit_);  // over every rank's particles
  const auto& st = solver_.stats();
  const double points = static_cast<double>(st.field_points);
  s.set_metric(seconds_metric_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  s.set_metric(interactions_metric_, points > 0 ? (st.node_interactions + st.pair_interactions) / points : 0.0);
  s.set_metric(dt_metric_, dt_limit_);
}

// Several ranks (docs/mpi.md §3): the walk of a one-rank run over every rank's particles, gathered
// in its order (AllMassive): the same tree and the same field, bit for bit; each rank walks for its
// own particles only (the mask; the replicated sinks on every rank) and keeps their field. The
// relative criterion's |a_old| is gathered into the same order, so every rank holds the one-rank
// run's array.
void TreeGravity::walk_distributed(State& s, const tree_gravity::Sources& local, tree_gravity::WalkOptions& opt,
                                   bool adaptive) {
  Particles& p = s.particles;
  const std::size_t n = massive_.n;
  all_.gather(p, massive_, local.eps);
  // Individual time steps: the walk for this rank's active particles only (as on one rank).
  all_.active_rows(active_.mask(), active_mask_, active_rows_);
  tree_gravity::Sources g = local;
  g.x = all_.x.data(), g.y = all_.y.data(), g.z = all_.z.data(), g.m = all_.m.data();
  g.n = all_.n;
  g.n_gas = static_cast<std::size_t>(world().sum(static_cast<long long>(massive_.n_gas)));
  g.eps = local.eps ? all_.length.data() : nullptr;
  if (adaptive) {
    std::vector<double> rho(n, 0.0);  // massive order: the gas first
    std::copy(p.rho.begin(), p.rho.begin() + static_cast<std::ptrdiff_t>(massive_.n_gas), rho.begin());
    all_rho_ = all_.gather_values(rho.data());
    g.rho = all_rho_.data();
  }
  opt.a_old = relative_ && a_old_.size() == all_.n ? a_old_.data() : nullptr;
  for (auto* v : {&all_gx_, &all_gy_, &all_gz_, &all_phi_}) v->assign(all_.n, 0.0);
  if (adaptive && solver_.zeta_over_omega().size() == all_.n) {
    // The correction term reads every neighbour's zeta/Omega of this evaluation, but a rank computes
    // its own particles' only: those first (terms_only), gathered, then the walk with every one current.
    tree_gravity::WalkOptions terms = opt;
    terms.terms_only = true;
    solver_.compute(g, terms, all_gx_.data(), all_gy_.data(), all_gz_.data(), all_phi_.data(), active_mask_.data());
    std::vector<double> mine(n);
    all_.pick(solver_.zeta_over_omega().data(), mine.data());
    solver_.restore_zeta_over_omega(all_.gather_values(mine.data()));
  }
  solver_.compute(g, opt, all_gx_.data(), all_gy_.data(), all_gz_.data(), all_phi_.data(), active_mask_.data());
  all_.pick(all_gx_.data(), gx_.data());
  all_.pick(all_gy_.data(), gy_.data());
  all_.pick(all_gz_.data(), gz_.data());
  all_.pick(all_phi_.data(), phi_.data());
  if (relative_) {  // |a| of the active particles; the others keep their last (after a change of the count: refreshed)
    const bool keep = !active_.all() && a_old_.size() == all_.n;
    const std::uint8_t* mask = active_.mask();
    std::vector<double> mag(n);
    for (std::size_t i = 0; i < n; ++i)
      mag[i] = keep && !mask[i] ? a_old_[all_.rows[i]] : std::sqrt(gx_[i] * gx_[i] + gy_[i] * gy_[i] + gz_[i] * gz_[i]);
    a_old_ = all_.gather_values(mag.data());
  }
}

double TreeGravity::dt_limit(const State&) const { return dt_limit_; }

void TreeGravity::dt_limits(const State& s, ParticleType type, double* limit) const {
  steps_.lower(s, type, dt_accuracy_, dt_limit_, limit);
}

// Checkpoints: the time-step limit of the last evaluation, which dt_limit returns at the start of the
// next step, (relative criterion) the accelerations' magnitudes the next walk opens nodes by, and
// (individual time steps) each particle's criterion for dt_limits. The tree, lists and softening
// lengths are rebuilt by every evaluation.
void TreeGravity::save_state(ModuleState& record) const {
  record.put("dt_limit", dt_limit_);
  if (relative_) record.put("a_old", a_old_);
  // Adaptive softening with individual steps: each particle's zeta/Omega of its last evaluation,
  // which the next sub-step reads for the inactive ones (tree_walk.hpp).
  if (!solver_.zeta_over_omega().empty()) record.put("zeta_over_omega", solver_.zeta_over_omega());
  steps_.save(record);
}

void TreeGravity::restore_state(const ModuleState& record) {
  dt_limit_ = record.real("dt_limit");
  steps_.restore(record);
  a_old_ = relative_ && record.has("a_old") ? record.reals("a_old") : std::vector<double>{};
  solver_.restore_zeta_over_omega(record.has("zeta_over_omega") ? record.reals("zeta_over_omega") : std::vector<double>{});
}

}  // namespace cloudfall::plugins
