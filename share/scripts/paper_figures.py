#!/usr/bin/python3
"""Rebuild the comparison figures and numbers of docs/reproduction.md from the runs of
scripts/reproduce-paper (out/paper/NAME/).

    /usr/bin/python3 share/scripts/paper_figures.py out/paper docs/figures

Writes PNGs to the figures folder and prints a summary (also saved as summary.txt there) of the
quantities the report compares with ML91: times to reach densities, the cooling/isothermal time
ratio, minimum temperatures against time, fragment counts, rotation-law fits. Runs that are missing
are skipped with a note.
"""

import glob
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import cf_stats  # noqa: E402
from cf_rho_max import time_to_reach  # noqa: E402

PY = "/usr/bin/python3"
RHO0 = 3.0 / (4.0 * np.pi)


def run(*args):
    r = subprocess.run([PY, *args], capture_output=True, text=True)
    return (r.stdout + r.stderr).strip()


def snapshot_near(run_dir, t):
    best, bt = None, 1e30
    for f in sorted(glob.glob(os.path.join(run_dir, "snapshot_*.h5"))):
        import h5py
        with h5py.File(f, "r") as h:
            tt = float(h["Header"].attrs["Time"])
        if abs(tt - t) < bt:
            best, bt = f, abs(tt - t)
    return best


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    root, figs = argv[1], argv[2]
    os.makedirs(figs, exist_ok=True)
    out = []
    have = lambda name: os.path.isfile(os.path.join(root, name, "stats.csv"))  # noqa: E731
    stats = {}
    for d in sorted(glob.glob(os.path.join(root, "*", "stats.csv"))):
        name = os.path.basename(os.path.dirname(d))
        try:
            stats[name] = cf_stats.load(d)
        except Exception as e:  # a run that is still going or broken
            out.append(f"{name}: cannot read stats.csv ({e})")
    out.append("run, t_end, rho_max(end)/rho0, T_min(end) [K], T_min at t_ff [K], wall [s]")
    for name, s in stats.items():
        t, rho, tmin, wall = s["time"], s["rho_max"], s["t_min"], s["wall_s"]
        k = int(np.argmin(np.abs(t - 1.111)))
        out.append(f"{name}, {t[-1]:.3g}, {rho[-1] / RHO0:.4g}, {tmin[-1]:.3g}, {tmin[k]:.3g}, {wall[-1]:.0f}")
    for a, b, tag in [("maclaurin_cooling_4k", "maclaurin_isothermal_4k", "maclaurin_4k"),
                      ("maclaurin_cooling_32k", "maclaurin_isothermal_32k", "maclaurin_32k"),
                      ("smooth_sphere_cooling", "smooth_sphere_isothermal", "smooth_sphere"),
                      ("perturbed_sphere_cooling", "perturbed_sphere_isothermal", "perturbed_sphere")]:
        if not (have(a) and have(b)):
            out.append(f"{tag}: runs missing, skipped")
            continue
        run(os.path.join(HERE, "cf_rho_max.py"), os.path.join(root, a, "stats.csv"), os.path.join(root, b, "stats.csv"),
            "--labels", "cooling,isothermal", "-o", os.path.join(figs, f"{tag}_rho_max.png"))
        ref = float(stats[a]["rho_max"][0])  # thresholds relative to the initial maximum density
        for f in (3, 10, 30, 100):
            ta, tb = time_to_reach(stats[a], f * ref), time_to_reach(stats[b], f * ref)
            ratio = tb / ta if np.isfinite(ta) and np.isfinite(tb) and ta > 0 else float("nan")
            out.append(f"{tag}: rho_max = {f} x its initial value ({ref:.4g}) reached at t = {ta:.3g} (cooling), "
                       f"{tb:.3g} (isothermal); ratio {ratio:.3g}")
    for name in stats:
        last = sorted(glob.glob(os.path.join(root, name, "snapshot_*.h5")))
        if not last:
            continue
        frag_dir = os.path.join(root, name, "fragments")
        txt = run(os.path.join(HERE, "cf_fragments.py"), last[-1], "--outdir", frag_dir, "--threshold-factor", "100",
                  "--min-members", "20")
        line = next((ln for ln in txt.splitlines() if " fragments (" in ln), txt)
        out.append(f"{name}: fragments in the last snapshot: {line.split(': ', 1)[-1]}")
    if have("smooth_sphere_cooling"):
        d = os.path.join(root, "smooth_sphere_cooling")
        s124 = snapshot_near(d, 1.24)
        if s124:
            out.append("smooth_sphere_cooling axis temperature: " + run(os.path.join(HERE, "cf_profiles.py"), "axis-temperature",
                                                                        s124, "-o", os.path.join(figs, "smooth_sphere_cooling_axis_T.png")).replace("\n", "; "))
            run(os.path.join(HERE, "cf_profiles.py"), "velocity-slice", s124, "-o",
                os.path.join(figs, "smooth_sphere_cooling_velocity_xz.png"))
        s313 = snapshot_near(d, 3.13)
        if s313:
            out.append("smooth_sphere_cooling rotation: " + run(os.path.join(HERE, "cf_profiles.py"), "rotation", s313,
                                                                 "-o", os.path.join(figs, "smooth_sphere_cooling_rotation.png")).replace("\n", "; "))
    if have("smooth_sphere_isothermal"):
        d = os.path.join(root, "smooth_sphere_isothermal")
        s = snapshot_near(d, 3.44)
        if s:
            out.append("smooth_sphere_isothermal rotation: " + run(os.path.join(HERE, "cf_profiles.py"), "rotation", s,
                                                                    "--fit-min", "0.5", "-o",
                                                                    os.path.join(figs, "smooth_sphere_isothermal_rotation.png")).replace("\n", "; "))
    text = "\n".join(out)
    print(text)
    with open(os.path.join(figs, "summary.txt"), "w") as f:
        f.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
