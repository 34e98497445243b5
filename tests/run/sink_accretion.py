"""A single sink accreting from a uniform cold cloud (issue 13, validation 2): its mass against the
analytic free-fall accretion history.

A sink of M_s = 0.1 sits at the centre of a uniform, static gas sphere of M_g = 1, R = 1 (code
units: 1 Msun, 5e16 cm) at 1 K (thermal/gravitational energy 0.03, so pressure is small). A shell
starting at r0 falls radially under the mass inside it, M(r0) = M_s + M_g (r0/R)^3, and reaches
the accretion radius r_acc after the radial Kepler time

    t(r0) = (r0^3 / 2 G M(r0))^(1/2) [ (x (1 - x))^(1/2) + arccos x^(1/2) ],  x = r_acc / r0.

t(r0) increases with r0 (no shell crossing: the inner shells feel the sink more), so by time t
the sink holds M_s + M_g (r0*/R)^3 with t(r0*) = t.

The run: the gas of a `sphere` run's first snapshot, plus the sink added to it as /PartType3,
started from that file with the `snapshot` initial conditions, adaptive SPH, tree gravity,
individual steps, and `bbp95` sinks (threshold out of reach: none forms).

Tolerances, from the measured run: the sink mass within 10% of the analytic at every 0.1 from
0.2 to 0.9. The accreted mass lags by 7-11% from t = 0.7. Four things keep it behind:
- the lattice's shells arrive in steps of about 50 particles (1% of M_g each);
- pressure slows the infall;
- gas is taken at cycle starts only (every 0.01);
- gas must pass the bound and angular-momentum tests.
The accreted mass must also be within 20% from t = 0.7, and grow monotonically.

usage: sink_accretion.py CLOUDFALL WORK_DIR"""
import math
import os
import shutil

import numpy as np

import runtools as rt

M_S, M_G, R, R_ACC = 0.1, 1.0, 1.0, 0.05
UNITS = "units: {mass: 1.0 Msun, length: 5.0e16 cm}\n"
GAS = ("run: {end_time: 1.0, max_steps: 0}\n" + UNITS +
       "initial_conditions: {plugin: sphere, particles: 4000, temperature: 1 K}\n"
       "eos: {plugin: isothermal, temperature: 1 K}\n"
       "hydro: {plugin: sph, smoothing: adaptive, neighbours: 50}\ngravity: {plugin: tree}\n")
ACCRETE = ("run: {end_time: 0.9, dt_max: 0.01, timesteps: individual}\n" + UNITS +
           "output: {snapshot_interval: 0.1}\n"
           "initial_conditions: {plugin: snapshot, file: ic.h5}\n"
           "eos: {plugin: isothermal, temperature: 1 K}\n"
           "hydro: {plugin: sph, smoothing: adaptive, neighbours: 50}\ngravity: {plugin: tree}\n"
           "sinks: {plugin: bbp95, density_threshold: 1 g/cm^3, accretion_radius: 2.5e15 cm}\n")


def t_fall(r0):
    x = R_ACC / r0
    if x >= 1:
        return 0.0
    m = M_S + M_G * (r0 / R) ** 3
    return math.sqrt(r0 ** 3 / (2 * m)) * (math.sqrt(x * (1 - x)) + math.acos(math.sqrt(x)))


def analytic_mass(t):
    lo, hi = R_ACC, R
    if t_fall(hi) <= t:
        return M_S + M_G
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if t_fall(mid) < t else (lo, mid)
    return M_S + M_G * (lo / R) ** 3


def add_sink(src, dst):
    shutil.copy(src, dst)
    with rt.h5py.File(dst, "a") as f:
        for key in ("NumPart_ThisFile", "NumPart_Total"):
            n = f["Header"].attrs[key].copy()
            n[3] = 1
            f["Header"].attrs[key] = n
        g = f.create_group("PartType3")
        g["Coordinates"] = np.zeros((1, 3))
        g["Velocities"] = np.zeros((1, 3))
        g["Masses"] = np.array([M_S])
        g["ParticleIDs"] = np.array([10 ** 6], dtype=np.int64)
        g["Softening"] = np.array([R_ACC])


def main():
    cloudfall, work = rt.cloudfall_from_args()
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    fail = rt.Failures()
    rc, out = rt.run(cloudfall, "run", rt.write(os.path.join(work, "gas.yaml"), GAS), "--output",
                     os.path.join(work, "gas"), "--quiet")
    if not fail.check(rc == 0, "making the gas failed (%d):\n%s" % (rc, out)):
        fail.finish()
    add_sink(os.path.join(work, "gas", "snapshot_0000.h5"), os.path.join(work, "ic.h5"))
    rc, out = rt.run(cloudfall, "run", rt.write(os.path.join(work, "accrete.yaml"), ACCRETE), "--output",
                     os.path.join(work, "accrete"), "--quiet", timeout=1200)
    if not fail.check(rc == 0, "the accretion run failed (%d):\n%s" % (rc, out)):
        fail.finish()
    header, rows = rt.stats_rows(os.path.join(work, "accrete", "stats.csv"))
    col = {name: k for k, name in enumerate(header)}
    fail.check(all(float(r[col["sinks.count"]]) == 1 for r in rows), "exactly one sink throughout")
    masses = [float(r[col["sinks.mass"]]) for r in rows]
    fail.check(all(b >= a for a, b in zip(masses, masses[1:])), "the sink's mass never decreases")
    for r in rows:
        t = float(r[col["time"]])
        if abs(t * 10 - round(t * 10)) > 1e-6 or t < 0.15:
            continue
        m, exact = float(r[col["sinks.mass"]]), analytic_mass(t)
        print("t = %.1f: sink mass %.4f, analytic %.4f (%+.1f%%), accreted %+.1f%%"
              % (t, m, exact, 100 * (m / exact - 1), 100 * ((m - M_S) / (exact - M_S) - 1)), flush=True)
        fail.check(abs(m / exact - 1) < 0.10, "t = %.1f: sink mass %.4f against %.4f" % (t, m, exact))
        if t > 0.65:
            fail.check(abs((m - M_S) / (exact - M_S) - 1) < 0.20,
                       "t = %.1f: accreted %.4f against %.4f" % (t, m - M_S, exact - M_S))
    # Mass is conserved to round-off: the last snapshot's gas and sink together.
    with rt.h5py.File(os.path.join(work, "accrete", "snapshot_0009.h5"), "r") as f:
        total = f["PartType0/Masses"][:].sum() + f["PartType3/Masses"][:].sum()
    fail.check(abs(total - (M_S + M_G)) < 1e-13, "gas + sink mass %.17g, not %.17g" % (total, M_S + M_G))
    fail.finish()


if __name__ == "__main__":
    main()
