#!/usr/bin/python3
"""Energy curves from a run's stats.csv: kinetic, thermal, potential, total, and total + radiated.

    /usr/bin/python3 share/scripts/cf_energy.py out/evrard/stats.csv -o energy.png

E_tot = e_kin + e_therm + e_pot; e_rad is the energy removed by cooling so far, so E_tot + e_rad is
the conserved quantity. Printed: the relative error (E_tot + e_rad - E0) / |E0| at the end and its
largest magnitude over the run (E0 = the first row), as the run log's energy line. Several files
give one figure with a panel per run.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cf_stats  # noqa: E402


def _pyplot():
    """matplotlib.pyplot with the Agg backend, imported on first use (keeps --help and errors fast)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt

COLUMNS = ("time", "e_kin", "e_therm", "e_pot", "e_rad")


def energies(stats):
    """Dictionary of arrays: time, kin, therm, pot, rad, tot (= kin + therm + pot), cons (= tot + rad)."""
    kin, th, pot, rad = (np.asarray(stats[c], dtype=float) for c in ("e_kin", "e_therm", "e_pot", "e_rad"))
    tot = kin + th + pot
    return {"time": np.asarray(stats["time"], dtype=float), "kin": kin, "therm": th, "pot": pot, "rad": rad,
            "tot": tot, "cons": tot + rad}


def relative_error(stats):
    """(final, max_abs): relative error of E_tot + e_rad against the first row."""
    e = energies(stats)["cons"]
    if e.size == 0:
        return float("nan"), float("nan")
    e0 = e[0]
    scale = abs(e0) if e0 != 0 else (np.nanmax(np.abs(e)) or 1.0)
    rel = (e - e0) / scale
    return float(rel[-1]), float(np.nanmax(np.abs(rel)))


def plot(stats_list, out, title=None):
    plt = _pyplot()
    n = len(stats_list)
    fig, axes = plt.subplots(n, 1, figsize=(7.5, 4.2 * n), squeeze=False)
    for ax, s in zip(axes[:, 0], stats_list):
        e = energies(s)
        t = e["time"]
        ax.plot(t, e["kin"], label="kinetic")
        ax.plot(t, e["therm"], label="thermal")
        ax.plot(t, e["pot"], label="potential")
        ax.plot(t, e["tot"], "k-", lw=1.8, label="total")
        if np.any(e["rad"] != 0):
            ax.plot(t, e["cons"], "k--", lw=1.2, label="total + radiated")
        final, worst = relative_error(s)
        ax.set_xlabel("t [τ]")
        ax.set_ylabel("energy [G M²/R]")
        ax.grid(True, alpha=0.25)
        ax.legend(loc="best", fontsize=9)
        ax.set_title(f"{title or s.label}: ΔE/|E0| = {final:.2e} (max {worst:.2e})", fontsize=10)
    return cf_stats.save_figure(fig, out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stats", nargs="+", help="stats.csv files or run folders")
    p.add_argument("-o", "--output", default="energy.png", help="PNG file (default: energy.png)")
    p.add_argument("--title", help="panel title (default: the run folder name)")
    a = p.parse_args(argv)
    try:
        runs = [cf_stats.load(s, required=COLUMNS) for s in a.stats]
    except cf_stats.StatsError as e:
        return cf_stats.error_exit("cf_energy", e)
    for s in runs:
        final, worst = relative_error(s)
        e = energies(s)
        print(f"{s.path}: {len(s)} rows, t = {e['time'][0]:.4g} .. {e['time'][-1]:.4g}; "
              f"E0 = {e['cons'][0]:.8g}, E_end + e_rad = {e['cons'][-1]:.8g}; "
              f"relative energy error {final:.3e} (max |error| {worst:.3e})")
    os.makedirs(os.path.dirname(os.path.abspath(a.output)), exist_ok=True)
    plot(runs, a.output, a.title)
    print(a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
