#include "cloudfall_core/run_log.hpp"

#include <fcntl.h>
#include <omp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <cmath>
#include <iostream>
#include <limits>

#include "cloudfall/comm.hpp"
#include "cloudfall/errors.hpp"

namespace cloudfall::core {

Totals compute_totals(const State& s, const DiagnosticView& v) {
  const Particles& p = s.particles;
  const std::size_t n = p.size();
  const double* x = v.x ? v.x : p.x.data();
  const double* y = v.y ? v.y : p.y.data();
  const double* z = v.z ? v.z : p.z.data();
  const double* vx = v.vx ? v.vx : p.vx.data();
  const double* vy = v.vy ? v.vy : p.vy.data();
  const double* vz = v.vz ? v.vz : p.vz.data();
  const double* u = v.u ? v.u : p.u.data();
  double ek = 0, et = 0, ep = 0, px = 0, py = 0, pz = 0, lx = 0, ly = 0, lz = 0, smv = 0;
  double rmax = 0, tmin = std::numeric_limits<double>::infinity(), tmax = -tmin, hmin = tmin;
#pragma omp parallel for reduction(+ : ek, et, ep, px, py, pz, lx, ly, lz, smv) \
    reduction(max : rmax, tmax) reduction(min : tmin, hmin) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const double m = p.m[i];
    const double v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    ek += 0.5 * m * v2;
    et += m * u[i];
    ep += 0.5 * m * p.phi[i];
    px += m * vx[i];
    py += m * vy[i];
    pz += m * vz[i];
    lx += m * (y[i] * vz[i] - z[i] * vy[i]);
    ly += m * (z[i] * vx[i] - x[i] * vz[i]);
    lz += m * (x[i] * vy[i] - y[i] * vx[i]);
    smv += m * std::sqrt(v2);
    rmax = std::max(rmax, p.rho[i]);
    tmin = std::min(tmin, p.T[i]);
    tmax = std::max(tmax, p.T[i]);
    if (p.h[i] > 0) hmin = std::min(hmin, p.h[i]);
  }
  // The other particle types: kinetic and potential energy, momentum and angular momentum.
  for (ParticleType type : all_particle_types) {
    if (type == ParticleType::Gas || !world().owns(type)) continue;  // a replicated type: rank 0's copy
    const ParticleSet& q = p.of(type);
    const std::size_t nq = q.size();
    if (nq == 0) continue;
    const DiagnosticView::Set& o = v.other[static_cast<int>(type)];
    const double* qx = o.x ? o.x : q.x.data();
    const double* qy = o.y ? o.y : q.y.data();
    const double* qz = o.z ? o.z : q.z.data();
    const double* qvx = o.vx ? o.vx : q.vx.data();
    const double* qvy = o.vy ? o.vy : q.vy.data();
    const double* qvz = o.vz ? o.vz : q.vz.data();
    for (std::size_t i = 0; i < nq; ++i) {
      const double m = q.m[i];
      const double v2 = qvx[i] * qvx[i] + qvy[i] * qvy[i] + qvz[i] * qvz[i];
      ek += 0.5 * m * v2;
      ep += 0.5 * m * q.phi[i];
      px += m * qvx[i];
      py += m * qvy[i];
      pz += m * qvz[i];
      lx += m * (qy[i] * qvz[i] - qz[i] * qvy[i]);
      ly += m * (qz[i] * qvx[i] - qx[i] * qvz[i]);
      lz += m * (qx[i] * qvy[i] - qy[i] * qvx[i]);
      smv += m * std::sqrt(v2);
    }
    // The particles' own angular momentum (particles.hpp, kSpinField).
    const FieldHandle spin = q.find_field(kSpinField);
    if (spin.valid() && q.extra_fields()[static_cast<std::size_t>(spin.index)].components == 3) {
      const double* j = q.data(spin);
      for (std::size_t i = 0; i < nq; ++i) {
        lx += j[3 * i];
        ly += j[3 * i + 1];
        lz += j[3 * i + 2];
      }
    }
  }
  // Over every rank (docs/mpi.md): the sums in rank order, the same on every rank.
  const Comm& w = world();
  if (w.distributed()) {
    double sums[10] = {ek, et, ep, px, py, pz, lx, ly, lz, smv};
    w.sum(sums, 10);
    ek = sums[0], et = sums[1], ep = sums[2], px = sums[3], py = sums[4], pz = sums[5];
    lx = sums[6], ly = sums[7], lz = sums[8], smv = sums[9];
    rmax = w.max(rmax);
    tmax = w.max(tmax);
    tmin = w.min(tmin);
    hmin = w.min(hmin);
  }
  const bool any_gas = w.sum(static_cast<long long>(n)) > 0;
  Totals t;
  t.e_kin = ek;
  t.e_therm = et;
  t.e_pot = ep;
  t.p[0] = px, t.p[1] = py, t.p[2] = pz;
  t.l[0] = lx, t.l[1] = ly, t.l[2] = lz;
  t.rho_max = rmax;
  t.t_min = any_gas ? tmin : 0;
  t.t_max = any_gas ? tmax : 0;
  t.h_min = std::isfinite(hmin) ? hmin : 0;
  t.sum_m_abs_v = smv;
  t.e_rad = s.e_rad() - (1.0 - v.step_fraction) * s.e_rad_last_step();
  return t;
}

namespace {

std::string errno_text() { return std::strerror(errno); }

}  // namespace

StatsWriter::~StatsWriter() {
  if (fd_ >= 0) ::close(fd_);
}

std::string StatsWriter::header(const std::vector<std::string>& metrics) const {
  std::string h = "step,time,dt,e_kin,e_therm,e_pot,e_rad,e_tot,px,py,pz,lx,ly,lz,rho_max,t_min,t_max,h_min,wall_s";
  for (const auto& m : metrics) h += "," + m;
  return h + "\n";
}

void StatsWriter::open(const std::string& path, const std::vector<std::string>& metrics) {
  metrics_ = metrics;
  open_table(path, header(metrics));
}

void StatsWriter::open_table(const std::string& path, const std::string& header_line) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error("cannot write " + path + ": " + errno_text());
  bytes_ = 0;
  append(header_line);
}

void StatsWriter::reopen(const std::string& path, const std::vector<std::string>& metrics, std::uint64_t length) {
  metrics_ = metrics;
  reopen_table(path, header(metrics), length);
}

void StatsWriter::reopen_table(const std::string& path, const std::string& want, std::uint64_t length) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd_ < 0) throw Error("cannot reopen " + path + " to continue it: " + errno_text());
  std::string got(want.size(), '\0');
  const ssize_t n = ::pread(fd_, got.data(), got.size(), 0);
  if (n != static_cast<ssize_t>(want.size()) || got != want)
    throw Error(path + " does not start with the columns of the checkpoint's run (was it edited?)");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || static_cast<std::uint64_t>(st.st_size) < length)
    throw Error(path + " is shorter than when the checkpoint was written (" + std::to_string(length) +
                " bytes): rows are missing");
  if (::ftruncate(fd_, static_cast<off_t>(length)) != 0) throw Error("cannot truncate " + path + ": " + errno_text());
  if (::lseek(fd_, static_cast<off_t>(length), SEEK_SET) < 0) throw Error("cannot seek in " + path + ": " + errno_text());
  bytes_ = length;
}

void StatsWriter::append(const std::string& text) {
  if (fd_ < 0 && path_.empty()) return;  // never opened: a rank other than 0 (docs/mpi.md)
  const char* p = text.data();
  std::size_t n = text.size();
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const std::string why = w < 0 ? errno_text() : std::string("nothing written");
      // Cut a partial row off again, so that the file keeps whole lines.
      if (::ftruncate(fd_, static_cast<off_t>(bytes_)) == 0) (void)::lseek(fd_, static_cast<off_t>(bytes_), SEEK_SET);
      throw Error("cannot write " + path_ + ": " + why);
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  bytes_ += text.size();
}

void StatsWriter::write(const State& s, const Totals& t, double wall_s) {
  std::ostringstream out;
  out.precision(12);
  out << s.step() << "," << s.time() << "," << s.dt() << "," << t.e_kin << "," << t.e_therm << "," << t.e_pot << ","
      << t.e_rad << "," << (t.e_kin + t.e_therm + t.e_pot) << "," << t.p[0] << "," << t.p[1] << "," << t.p[2] << ","
      << t.l[0] << "," << t.l[1] << "," << t.l[2] << "," << t.rho_max << "," << t.t_min << "," << t.t_max << ","
      << t.h_min << "," << wall_s;
  for (const auto& m : metrics_) out << "," << s.metric(m);
  out << "\n";
  append(out.str());
}

void StatsWriter::flush() {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0 && errno != EINVAL) throw Error("cannot flush " + path_ + ": " + errno_text());
}

}  // namespace cloudfall::core
