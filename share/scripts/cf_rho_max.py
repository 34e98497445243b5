#!/usr/bin/python3
"""Maximum density against time from one or more runs' stats.csv (ML91 Fig. 8).

    /usr/bin/python3 share/scripts/cf_rho_max.py out/cool/stats.csv out/iso/stats.csv -o rho_max.png
    /usr/bin/python3 share/scripts/cf_rho_max.py out/cool out/iso --ratio-at 10

The plot has rho_max in code units (M/R^3; the initial mean density of the ML91 sphere is 3/(4 pi))
on the left axis and in g/cm^3 on the right, log scale, against time in tau = (R^3/GM)^1/2 (bottom)
and Myr (top). The density unit comes from the run's snapshot (/Units) or config.resolved.yaml
(units.mass [Msun] / units.length [pc]^3); runs with different units get a warning and the right
axis follows the first run.

--ratio-at RHO prints, for each run, the first time at which rho_max >= RHO (code units), and the
ratio t(run 2) / t(run 1) of the first two runs (ML91 10.1: the isothermal disk reaches the cooling
disk's densities "about 3 times later"; list the isothermal run second to get ~3).
"""

import argparse
import math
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

RHO0 = 3.0 / (4.0 * math.pi)


def time_to_reach(stats, rho):
    """First time at which rho_max >= rho (code units), linearly interpolated between log rows;
    NaN if never reached. `stats`: a cf_stats.Stats, a dict with 'time' and 'rho_max', or a path."""
    if isinstance(stats, str):
        stats = cf_stats.load(stats)
    t = np.asarray(stats["time"], dtype=float)
    r = np.asarray(stats["rho_max"], dtype=float)
    ok = np.isfinite(t) & np.isfinite(r)
    t, r = t[ok], r[ok]
    hit = np.nonzero(r >= rho)[0]
    if hit.size == 0:
        return float("nan")
    k = int(hit[0])
    if k == 0 or r[k - 1] <= 0 or r[k] <= 0:
        return float(t[k])
    # interpolate in log rho between the last row below and the first row at/above
    f = (math.log(rho) - math.log(r[k - 1])) / (math.log(r[k]) - math.log(r[k - 1]))
    return float(t[k - 1] + f * (t[k] - t[k - 1]))


def ratio_at(stats_list, rho):
    """(times, ratio): the time each run first reaches rho, and times[1] / times[0] (NaN if undefined)."""
    times = [time_to_reach(s, rho) for s in stats_list]
    ratio = float("nan")
    if len(times) >= 2 and np.isfinite(times[0]) and np.isfinite(times[1]) and times[0] > 0:
        ratio = times[1] / times[0]
    return times, ratio


def plot(stats_list, out, labels=None, title=None, rho0_line=True):
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    u0 = stats_list[0].units
    for i, s in enumerate(stats_list):
        t, r = s["time"], s["rho_max"]
        good = r > 0
        if not good.any():
            print(f"cf_rho_max: warning: '{s.path}' has no positive rho_max (a run without hydrodynamics?)",
                  file=sys.stderr)
        label = labels[i] if labels and i < len(labels) else s.label
        ax.semilogy(t[good], r[good], "-", lw=1.5, label=label)
        if abs(s.units["density_g_cm3"] / u0["density_g_cm3"] - 1) > 1e-6:
            print(f"cf_rho_max: warning: '{s.path}' has a different density unit "
                  f"({s.units['density_g_cm3']:.4g} g/cm^3) from the first run; the right axis follows the first",
                  file=sys.stderr)
    if rho0_line:
        ax.axhline(RHO0, color="0.6", ls=":", lw=1, label="initial mean 3/(4π)")
    ax.set_xlabel("t [τ = (R³/GM)^½]")
    ax.set_ylabel("ρ_max [M/R³]")
    ax.legend(loc="best", fontsize=9)
    ax.grid(True, which="both", alpha=0.25)
    dens = u0["density_g_cm3"]
    sec = ax.secondary_yaxis("right", functions=(lambda y: y * dens, lambda y: y / dens))
    sec.set_ylabel("ρ_max [g/cm³]")
    tmyr = u0["time_s"] / (1e6 * cf_stats.YEAR_S)
    top = ax.secondary_xaxis("top", functions=(lambda x: x * tmyr, lambda x: x / tmyr))
    top.set_xlabel("t [Myr]")
    fig.suptitle(title or "maximum density (ML91 Fig. 8)", fontsize=10)
    return cf_stats.save_figure(fig, out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("stats", nargs="+", help="stats.csv files or run folders")
    p.add_argument("-o", "--output", default="rho_max.png", help="PNG file (default: rho_max.png)")
    p.add_argument("--labels", help="comma-separated legend labels (default: run folder names)")
    p.add_argument("--title", help="plot title")
    p.add_argument("--ratio-at", type=float, metavar="RHO",
                   help="print the first time each run reaches rho_max >= RHO (code units) and t2/t1")
    p.add_argument("--ratio-at-factor", type=float, metavar="F",
                   help="as --ratio-at with RHO = F x the initial mean density 3/(4 pi)")
    a = p.parse_args(argv)
    try:
        runs = [cf_stats.load(s, required=("time", "rho_max")) for s in a.stats]
    except cf_stats.StatsError as e:
        return cf_stats.error_exit("cf_rho_max", e)
    labels = a.labels.split(",") if a.labels else None
    for s in runs:
        r = s["rho_max"]
        print(f"{s.path}: {len(s)} rows, t = {np.nanmin(s['time']):.4g} .. {np.nanmax(s['time']):.4g}, "
              f"rho_max = {np.nanmax(r) if len(r) else float('nan'):.4g} code = "
              f"{(np.nanmax(r) if len(r) else float('nan')) * s.units['density_g_cm3']:.4g} g/cm^3 "
              f"(units from {s.units_source})")
    rho = a.ratio_at
    if a.ratio_at_factor is not None:
        rho = a.ratio_at_factor * RHO0
    if rho is not None:
        times, ratio = ratio_at(runs, rho)
        print(f"first time rho_max >= {rho:.6g} (code) = {rho * runs[0].units['density_g_cm3']:.4g} g/cm^3:")
        for s, t in zip(runs, times):
            print(f"  {s.path}: t = {t:.6g}" if np.isfinite(t) else f"  {s.path}: never reached")
        if len(runs) >= 2:
            print(f"ratio t2/t1 = {ratio:.4g}" if np.isfinite(ratio) else "ratio t2/t1 = nan (not reached by both)")
    out = a.output
    d = os.path.dirname(os.path.abspath(out))
    os.makedirs(d, exist_ok=True)
    plot(runs, out, labels, a.title)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
