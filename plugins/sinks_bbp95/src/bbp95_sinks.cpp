#include "bbp95_sinks.hpp"

#include <cloudfall/comm.hpp>
#include <cloudfall/errors.hpp>
#include <cloudfall/neighbours.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>

#include "gas_rows.hpp"
#include "sink_physics.hpp"

namespace cloudfall::plugins {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

sinks::Body body_of(const ParticleSet& q, std::size_t i, const double* spin) {
  sinks::Body b;
  b.m = q.m[i];
  b.x = {q.x[i], q.y[i], q.z[i]};
  b.v = {q.vx[i], q.vy[i], q.vz[i]};
  b.a = {q.ax[i], q.ay[i], q.az[i]};
  if (spin) b.spin = {spin[3 * i], spin[3 * i + 1], spin[3 * i + 2]};
  return b;
}

void store(ParticleSet& q, std::size_t i, const sinks::Body& b, double* spin) {
  q.m[i] = b.m;
  q.x[i] = b.x[0], q.y[i] = b.x[1], q.z[i] = b.x[2];
  q.vx[i] = b.v[0], q.vy[i] = b.v[1], q.vz[i] = b.v[2];
  q.ax[i] = b.a[0], q.ay[i] = b.a[1], q.az[i] = b.a[2];
  for (int c = 0; c < 3; ++c) spin[3 * i + static_cast<std::size_t>(c)] = b.spin[static_cast<std::size_t>(c)];
}

double dist2(const ParticleSet& a, std::size_t i, const ParticleSet& b, std::size_t j) {
  const double dx = a.x[i] - b.x[j], dy = a.y[i] - b.y[j], dz = a.z[i] - b.z[j];
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

ParamSpec Bbp95Sinks::describe() {
  ParamSpec s("bbp95",
              "sink particles (Bate, Bonnell & Price 1995): created from dense, collapsing, bound gas; accrete bound gas "
              "inside the accretion radius; optional merging");
  s.required<double>("density_threshold", "gas denser than this may become a sink (creation checks permitting)")
      .unit("g/cm^3")
      .min_exclusive(0.0);
  s.required<double>("accretion_radius",
                     "radius of the sink's accretion volume, also the radius of the gas group tested at creation")
      .unit("cm")
      .min_exclusive(0.0);
  s.optional_unset<double>("softening",
                           "gravitational softening length of the sinks (cubic spline, as the gas; default: the "
                           "accretion radius)")
      .unit("cm")
      .min_exclusive(0.0);
  s.optional_unset<double>("exclusion_radius",
                           "no sink forms closer than this to an existing sink (default: twice the accretion radius)")
      .unit("cm")
      .min(0.0);
  s.optional<double>("merge_radius", 0.0,
                     "two sinks closer than this and bound to each other merge into one; 0: sinks never merge")
      .unit("cm")
      .min(0.0);
  s.optional<long long>("min_particles", 8, "fewest gas particles inside the accretion radius for a sink to form")
      .min(2.0);
  s.optional<double>("dt_orbit", 0.02,
                     "time step of a sink at most this fraction of (r^3 / G(M_1 + M_2))^(1/2) to its nearest sink; 0: no limit")
      .range(0.0, 1.0);
  return s;
}

Bbp95Sinks::Bbp95Sinks(const Params& p, const RunContext& ctx)
    : units_(ctx.units),
      rho_threshold_(p.get<double>("density_threshold") / ctx.units.density_g_cm3),
      r_acc_(p.get<double>("accretion_radius") / ctx.units.length_cm),
      softening_(p.has("softening") ? p.get<double>("softening") / ctx.units.length_cm : r_acc_),
      r_exclusion_(p.has("exclusion_radius") ? p.get<double>("exclusion_radius") / ctx.units.length_cm : 2.0 * r_acc_),
      r_merge_(p.get<double>("merge_radius") / ctx.units.length_cm),
      min_members_(p.get<long long>("min_particles")),
      dt_orbit_(p.get<double>("dt_orbit")) {}

void Bbp95Sinks::declare_fields(Particles& p) {
  ParticleSet& q = p.sinks();
  f_radius_ = q.declare({"AccretionRadius", 1, "code_length", "radius inside which the sink accretes bound gas"});
  f_formed_ = q.declare({"FormationTime", 1, "code_time", "time at which the sink was created"});
  f_spin_ = q.declare({kSpinField, 3, "code_mass*code_length*code_velocity",
                       "angular momentum of the sink about its own centre (the accreted gas's, at accretion)"});
  f_accreted_ = q.declare({"AccretedMass", 1, "code_mass", "gas mass taken in, at creation and since"});
  f_rate_ = q.declare({"AccretionRate", 1, "code_mass/code_time",
                       "mass accreted between the last two full synchronisations over the time between them"});
  f_synced_ = q.declare({"AccretedMassAtSync", 1, "code_mass", "AccretedMass at the last full synchronisation", false});
}

void Bbp95Sinks::setup(State& s) {
  m_count_ = s.declare_metric("sinks.count", "number of sink particles");
  m_mass_ = s.declare_metric("sinks.mass", "total mass of the sink particles (code units)");
  m_formed_ = s.declare_metric("sinks.formed", "sinks created so far");
  m_accreted_ = s.declare_metric("sinks.accreted", "gas particles accreted so far (creation included)");
  if (next_id_ < 0) next_id_ = world().max(static_cast<long long>(s.particles.next_id()));  // over every rank
  last_time_ = s.time();
  ParticleSet& q = s.particles.sinks();
  // Sinks of the initial conditions (a snapshot) without these fields get the configured ones.
  double* radius = q.data(f_radius_);
  const double* accreted = q.data(f_accreted_);
  double* synced = q.data(f_synced_);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!(q.h[i] > 0)) q.h[i] = softening_;
    if (!(radius[i] > 0)) radius[i] = r_acc_;
    if (synced[i] == 0) synced[i] = accreted[i];  // a snapshot's sinks: their rate starts from now
  }
  double mass = 0;
  for (double m : q.m) mass += m;
  s.set_metric(m_count_, static_cast<double>(q.size()));
  s.set_metric(m_mass_, mass);
}

// BBP95's accretion: each gas particle inside some sink's accretion radius that is bound to it and
// would not orbit outside the radius goes to the sink it is most bound to. OpenMP over the gas;
// the sums over each sink run serially in particle order, so the result is the same for any
// thread count.
void Bbp95Sinks::accrete(State& s, SinkUpdate& out, std::vector<std::uint8_t>& gone, std::vector<double>& gained) {
  Particles& p = s.particles;
  ParticleSet& q = p.sinks();
  const std::size_t ns = q.size();
  if (ns == 0) return;
  // With individual steps, at a sub-step: only gas whose step ends now, into sinks whose step
  // ends now, so that both have their velocities of this instant.
  const ActiveSet& act = s.active();
  const auto n = static_cast<std::ptrdiff_t>(act.count(ParticleType::Gas, p.size()));
  std::vector<int> target(p.size(), -1);
  const double* ra = q.data(f_radius_);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t si = 0; si < n; ++si) {
    const std::size_t i = act.at(ParticleType::Gas, static_cast<std::size_t>(si));
    double best = kInf;
    for (std::size_t k = 0; k < ns; ++k) {
      if (!act.active(ParticleType::Sink, k) || dist2(p, i, q, k) >= ra[k] * ra[k]) continue;
      const sinks::Vec3 dx{p.x[i] - q.x[k], p.y[i] - q.y[k], p.z[i] - q.z[k]};
      const sinks::Vec3 dv{p.vx[i] - q.vx[k], p.vy[i] - q.vy[k], p.vz[i] - q.vz[k]};
      const sinks::BoundTest t = sinks::accretion_test(dx, dv, q.m[k], p.m[i], ra[k]);
      if (t.accrete && t.energy < best) best = t.energy, target[i] = static_cast<int>(k);
    }
  }
  // Every rank's accreted particles, in ID order, each added to its sink in that order: the same
  // sums on every rank (the sinks are replicated) and on any rank count.
  std::vector<std::size_t> mine;
  std::vector<double> tag;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (target[i] < 0) continue;
    mine.push_back(i);
    tag.push_back(target[i]);
    gone[i] = 1;
    out.removed_gas.push_back(i);
  }
  const sinks::GasRows g = sinks::gather_gas(p, act, mine, tag);
  double* spin = q.data(f_spin_);
  std::vector<sinks::Body> bodies(ns);
  for (std::size_t k = 0; k < ns; ++k) bodies[k] = body_of(q, k, spin);
  for (std::size_t j = 0; j < g.size(); ++j) {
    const auto k = static_cast<std::size_t>(g.tag[j]);
    sinks::Body b;
    b.m = g.m[j];
    b.x = {g.x[j], g.y[j], g.z[j]};
    b.v = {g.vx[j], g.vy[j], g.vz[j]};
    b.a = {g.ax[j], g.ay[j], g.az[j]};
    sinks::absorb(bodies[k], b);
    gained[k] += g.m[j];
    ++accreted_;
  }
  for (std::size_t k = 0; k < ns; ++k)
    if (gained[k] > 0) store(q, k, bodies[k], spin);
}

// Sinks closer than merge_radius and bound to each other become one (the older, lower index,
// keeps its id), conserving mass, momentum and angular momentum as accretion does.
void Bbp95Sinks::merge(State& s, SinkUpdate& out, std::vector<double>& gained) {
  if (!(r_merge_ > 0)) return;
  ParticleSet& q = s.particles.sinks();
  double* spin = q.data(f_spin_);
  double* formed = q.data(f_formed_);
  double* radius = q.data(f_radius_);
  double* acc = q.data(f_accreted_);
  double* synced = q.data(f_synced_);
  const ActiveSet& act = s.active();
  std::vector<std::uint8_t> dead(q.size(), 0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (dead[i] || !act.active(ParticleType::Sink, i)) continue;
    for (std::size_t j = i + 1; j < q.size(); ++j) {
      if (dead[j] || !act.active(ParticleType::Sink, j) || dist2(q, i, q, j) >= r_merge_ * r_merge_) continue;
      const sinks::Vec3 dx{q.x[j] - q.x[i], q.y[j] - q.y[i], q.z[j] - q.z[i]};
      const sinks::Vec3 dv{q.vx[j] - q.vx[i], q.vy[j] - q.vy[i], q.vz[j] - q.vz[i]};
      const double r = std::sqrt(dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2]);
      if (0.5 * (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]) - (q.m[i] + q.m[j]) / std::max(r, 1e-300) >= 0) continue;
      sinks::Body a = body_of(q, i, spin);
      sinks::absorb(a, body_of(q, j, spin));
      store(q, i, a, spin);
      formed[i] = std::min(formed[i], formed[j]);
      radius[i] = std::max(radius[i], radius[j]);
      acc[i] += acc[j];
      synced[i] += synced[j];
      gained[i] += gained[j];
      dead[j] = 1;
      out.removed_sinks.push_back(j);
      ++merged_;
      if (s.log)
        s.log->info("sinks: sink " + std::to_string(q.id[j]) + " merged into sink " + std::to_string(q.id[i]) +
                    " at t = " + num(s.time()));
    }
  }
}

// Creation: every gas particle above the density threshold and farther than the exclusion radius
// from every sink is a candidate; in order of decreasing density (ties: lower id first), the
// candidate's group, itself and the gas within the accretion radius, is tested (sink_physics.hpp)
// and, when every check passes, replaced by one sink. Serial: candidates are few. On several
// ranks the candidates and the gas around them are gathered from every rank, and every rank runs
// the loop on the same rows in ID order, so that the sinks stay the same on every rank.
void Bbp95Sinks::create(State& s, std::vector<std::uint8_t>& gone, SinkUpdate& out) {
  Particles& p = s.particles;
  ParticleSet& q = p.sinks();
  const ActiveSet& act = s.active();
  const Comm& w = world();
  auto free_of_sinks = [&](double x, double y, double z) {
    for (std::size_t k = 0; k < q.size(); ++k) {
      const double dx = x - q.x[k], dy = y - q.y[k], dz = z - q.z[k];
      if (dx * dx + dy * dy + dz * dz < r_exclusion_ * r_exclusion_) return false;
    }
    return true;
  };
  std::vector<double> mine_xyz;  // this rank's candidates
  std::vector<std::uint8_t> is_cand(p.size(), 0);
  const std::size_t n_active = act.count(ParticleType::Gas, p.size());
  for (std::size_t a = 0; a < n_active; ++a) {
    const std::size_t i = act.at(ParticleType::Gas, a);
    if (gone[i] || !(p.rho[i] > rho_threshold_) || !free_of_sinks(p.x[i], p.y[i], p.z[i])) continue;
    is_cand[i] = 1;
    mine_xyz.insert(mine_xyz.end(), {p.x[i], p.y[i], p.z[i]});
  }
  // The groups may span ranks: every rank's gas within the accretion radius of any candidate is
  // gathered to every rank (gas_rows.hpp), and every rank runs the same serial loop over it.
  const std::vector<double> cand_xyz = w.all_gather(mine_xyz);
  if (cand_xyz.empty()) return;
  NeighbourBuffer buf;
  std::vector<std::size_t> near;
  {
    CellList cells;
    cells.build(p.x.data(), p.y.data(), p.z.data(), p.size(), r_acc_, p.domain);
    std::vector<std::uint8_t> taken(p.size(), 0);
    for (std::size_t c = 0; c < cand_xyz.size(); c += 3) {
      cells.collect(cand_xyz[c], cand_xyz[c + 1], cand_xyz[c + 2], r_acc_, buf);
      for (std::size_t k = 0; k < buf.count; ++k) {
        const std::size_t j = cells.order()[buf.j[k]];
        if (!gone[j]) taken[j] = 1;
      }
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      if (taken[i] || is_cand[i]) near.push_back(i);
  }
  std::vector<double> tag(near.size());
  for (std::size_t k = 0; k < near.size(); ++k) tag[k] = is_cand[near[k]];
  const sinks::GasRows r = sinks::gather_gas(p, act, near, tag);
  std::vector<std::size_t> cand;
  for (std::size_t j = 0; j < r.size(); ++j)
    if (r.tag[j] != 0) cand.push_back(j);
  std::sort(cand.begin(), cand.end(), [&](std::size_t a, std::size_t b) {
    return r.rho[a] != r.rho[b] ? r.rho[a] > r.rho[b] : r.id[a] < r.id[b];
  });
  CellList cells;
  cells.build(r.x.data(), r.y.data(), r.z.data(), r.size(), r_acc_, p.domain);
  std::vector<std::uint8_t> taken(r.size(), 0);
  sinks::Group g;
  for (std::size_t c : cand) {
    // The sinks made earlier in this loop count too.
    if (taken[c] || !free_of_sinks(r.x[c], r.y[c], r.z[c])) continue;
    cells.collect(r.x[c], r.y[c], r.z[c], r_acc_, buf);
    std::vector<std::size_t> members;
    bool synchronised = true;  // at a sub-step: every member's step ends now (else: later)
    for (std::size_t k = 0; k < buf.count; ++k) {
      const std::size_t j = cells.order()[buf.j[k]];
      if (taken[j]) continue;
      members.push_back(j);
      synchronised = synchronised && r.active[j];
    }
    if (!synchronised) continue;
    std::sort(members.begin(), members.end());  // ID order
    g = sinks::Group{};
    std::size_t at = 0;
    for (std::size_t j : members) {
      if (j == c) at = g.size();
      g.x.push_back(r.x[j]), g.y.push_back(r.y[j]), g.z.push_back(r.z[j]);
      g.vx.push_back(r.vx[j]), g.vy.push_back(r.vy[j]), g.vz.push_back(r.vz[j]);
      g.ax.push_back(r.ax[j]), g.ay.push_back(r.ay[j]), g.az.push_back(r.az[j]);
      g.m.push_back(r.m[j]), g.h.push_back(r.h[j]), g.u.push_back(r.u[j]), g.phi.push_back(r.phi[j]);
    }
    sinks::GroupEnergies e;
    const sinks::Verdict v = sinks::creation_verdict(g, at, static_cast<std::size_t>(min_members_), &e);
    if (v != sinks::Verdict::Formed) {
      ++rejected_[static_cast<int>(v)];
      continue;
    }
    const sinks::Body b = sinks::merge_group(g);
    const std::size_t k = q.size();
    q.resize(k + 1);
    q.id[k] = next_id_++;
    q.h[k] = softening_;
    q.phi[k] = r.phi[c];
    double* spin = q.data(f_spin_);
    store(q, k, b, spin);
    // merge_group's spin is the members' angular momentum about the centre of mass.
    q.data(f_radius_)[k] = r_acc_;
    q.data(f_formed_)[k] = s.time();
    q.data(f_accreted_)[k] = b.m;
    q.data(f_synced_)[k] = b.m;
    q.data(f_rate_)[k] = 0.0;
    for (std::size_t j : members) taken[j] = 1;
    accreted_ += static_cast<long long>(members.size());
    ++formed_;
    if (s.log)
      s.log->info("sinks: sink " + std::to_string(q.id[k]) + " formed at t = " + num(s.time()) + " (" +
                  num(s.time() * units_.time_s / constants::year / 1e3) + " kyr) from " + std::to_string(members.size()) +
                  " gas particles: " + num(b.m * units_.mass_g / constants::M_sun) + " Msun at (" + num(b.x[0]) + ", " +
                  num(b.x[1]) + ", " + num(b.x[2]) + "); thermal/|grav| = " + num(e.alpha()) +
                  ", rotational/|grav| = " + num(e.beta()));
  }
  // This rank's members leave.
  for (std::size_t j = 0; j < r.size(); ++j)
    if (taken[j] && r.rank[j] == w.rank()) {
      gone[r.index[j]] = 1;
      out.removed_gas.push_back(r.index[j]);
    }
}

void Bbp95Sinks::update(State& s, SinkUpdate& out) {
  Particles& p = s.particles;
  ParticleSet& q = p.sinks();
  std::vector<std::uint8_t> gone(p.size(), 0);
  std::vector<double> gained(q.size(), 0.0);
  accrete(s, out, gone, gained);
  merge(s, out, gained);
  double* acc = q.data(f_accreted_);
  for (std::size_t k = 0; k < gained.size(); ++k) acc[k] += gained[k];
  // The rate over the interval since the last full synchronisation (every update with global
  // steps; with individual steps the sub-steps' accretion is summed until the cycle ends).
  const bool synchronised = s.active().all();
  if (synchronised) {
    const double interval = s.time() - last_time_;
    double* rate = q.data(f_rate_);
    double* synced = q.data(f_synced_);
    for (std::size_t k = 0; k < gained.size(); ++k) {
      rate[k] = interval > 0 ? (acc[k] - synced[k]) / interval : 0.0;
      synced[k] = acc[k];
    }
  }
  create(s, gone, out);
  if (synchronised) last_time_ = s.time();
  // Sinks merged away leave at the core's removal; the metrics count the survivors.
  std::vector<std::uint8_t> dead(q.size(), 0);
  for (std::size_t j : out.removed_sinks) dead[j] = 1;
  double mass = 0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < q.size(); ++k)
    if (!dead[k]) mass += q.m[k], ++count;
  s.set_metric(m_count_, static_cast<double>(count));
  s.set_metric(m_mass_, mass);
  s.set_metric(m_formed_, static_cast<double>(formed_));
  s.set_metric(m_accreted_, static_cast<double>(accreted_));
}

double Bbp95Sinks::orbit_dt(const ParticleSet& q, std::size_t i) const {
  double dt = kInf;
  for (std::size_t j = 0; j < q.size(); ++j) {
    if (j == i) continue;
    const double r2 = dist2(q, i, q, j);
    dt = std::min(dt, dt_orbit_ * std::sqrt(r2 * std::sqrt(r2) / (q.m[i] + q.m[j])));
  }
  return dt;
}

double Bbp95Sinks::dt_limit(const State& s) const {
  if (!(dt_orbit_ > 0)) return kInf;
  const ParticleSet& q = s.particles.sinks();
  double dt = kInf;
  for (std::size_t i = 0; i < q.size(); ++i) dt = std::min(dt, orbit_dt(q, i));
  return dt;
}

// The sinks' own steps: the orbit criterion against the other sinks, and with individual steps no
// longer than the shortest gas step in the run, so that a sink's step ends whenever the step of
// any gas particle it could accrete does (accretion takes only particles whose steps end at the
// same instant, which keeps momentum exact). The shortest step rather than that of the gas near
// the sink: the gas arrives during the sink's step, and the accretion volume of a new sink is
// empty. Sinks are few, so their evaluations at every sub-step cost little.
void Bbp95Sinks::dt_limits(const State& s, ParticleType t, double* limit) const {
  if (t != ParticleType::Sink) return;
  const ParticleSet& q = s.particles.sinks();
  const ActiveSet& a = s.active();
  const std::size_t count = a.count(t, q.size());
  if (dt_orbit_ > 0)
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = a.at(t, k);
      limit[i] = std::min(limit[i], orbit_dt(q, i));
    }
  const double* gas_dt = a.of(ParticleType::Gas).dt;
  if (!a.individual || !gas_dt || count == 0) return;
  double shortest = kInf;
  for (std::size_t j = 0; j < s.particles.size(); ++j)
    if (gas_dt[j] > 0) shortest = std::min(shortest, gas_dt[j]);
  shortest = world().min(shortest);  // every rank holds every sink, so every rank is here
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = a.at(t, k);
    limit[i] = std::min(limit[i], shortest);
  }
}

void Bbp95Sinks::finish(State& s) {
  if (!s.log) return;
  const ParticleSet& q = s.particles.sinks();
  double mass = 0;
  for (double m : q.m) mass += m;
  std::string msg = "sinks: " + std::to_string(q.size()) + " sinks, " + num(mass * units_.mass_g / constants::M_sun) +
                    " Msun; " + std::to_string(formed_) + " formed, " + std::to_string(merged_) + " merged, " +
                    std::to_string(accreted_) + " gas particles taken in";
  long long rejected = 0;
  for (int v = 1; v < 7; ++v) rejected += rejected_[v];
  if (rejected > 0) {
    msg += "; candidates refused:";
    for (int v = 1; v < 7; ++v)
      if (rejected_[v] > 0)
        msg += std::string(" ") + std::to_string(rejected_[v]) + " " + sinks::verdict_name(static_cast<sinks::Verdict>(v)) + ";";
  }
  s.log->info(msg);
}

void Bbp95Sinks::save_state(ModuleState& st) const {
  st.put("next_id", next_id_);
  st.put("last_time", last_time_);
  st.put("formed", formed_);
  st.put("accreted", accreted_);
  st.put("merged", merged_);
  st.put("rejected", std::vector<long long>(std::begin(rejected_), std::end(rejected_)));
}

void Bbp95Sinks::restore_state(const ModuleState& st) {
  next_id_ = st.integer("next_id");
  last_time_ = st.real("last_time");
  formed_ = st.integer("formed");
  accreted_ = st.integer("accreted");
  merged_ = st.integer("merged");
  const std::vector<long long>& r = st.integers("rejected");
  for (std::size_t v = 0; v < 7 && v < r.size(); ++v) rejected_[v] = r[v];
}

}  // namespace cloudfall::plugins
