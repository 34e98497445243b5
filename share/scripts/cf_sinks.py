#!/usr/bin/python3
"""Sink particles of a cloudfall run from its sinks.csv: each sink's mass (or another column) against time.

    /usr/bin/python3 share/scripts/cf_sinks.py out/run -o sinks.png        # or out/run/sinks.csv
    /usr/bin/python3 share/scripts/cf_sinks.py out/run --column AccretionRate --log
    /usr/bin/python3 share/scripts/cf_sinks.py out/run --mass-function -o imf.png   # dN/dlog M at the end

    import cf_sinks
    run = cf_sinks.load("out/run")          # {id: {"time": array, "mass": array, ...}}, code units
    run.sinks[3]["mass"], run.units["mass_g"]

sinks.csv (written by the core at every stats.csv row while the run has or can make sinks) has a
header row step,time,id,mass,x,y,z,vx,vy,vz, then the sink module's registered output fields by
name (vectors as NAME_x, NAME_y, NAME_z), and one line per sink per row, in code units. The units
come from the run folder as for stats.csv (cf_stats.run_units). Prints each sink's final mass.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cf_stats  # noqa: E402

MSUN_G = cf_stats.MSUN_G
REQUIRED = ("step", "time", "id", "mass")


class SinksError(Exception):
    """A sinks.csv that cannot be read, with the path in the message."""


class SinkRun:
    def __init__(self, path, columns, sinks, units, units_source):
        self.path = path
        self.columns = columns          # the header's names
        self.sinks = sinks              # id -> {column: float array over the rows}, in time order
        self.units = units
        self.units_source = units_source

    def final_masses(self):
        """(id, last time, last mass) of each sink, in id order."""
        return [(i, float(s["time"][-1]), float(s["mass"][-1])) for i, s in sorted(self.sinks.items())]


def masses_at_end(run):
    """Masses (code units) of the sinks that exist at the last row (merged-away sinks left out)."""
    if not run.sinks:
        return np.zeros(0)
    t_end = max(float(s["time"][-1]) for s in run.sinks.values())
    return np.array([float(s["mass"][-1]) for _, s in sorted(run.sinks.items()) if float(s["time"][-1]) == t_end])


def plot_mass_function(run, out, bins_per_decade=4, title=None):
    """dN/dlog10 M of the sinks at the last row, in Msun, on log bins of 1/bins_per_decade dex."""
    m = masses_at_end(run) * run.units["mass_g"] / MSUN_G
    fig, ax = plt.subplots(figsize=(7, 5))
    if len(m):
        lo, hi = np.floor(np.log10(m.min()) * bins_per_decade), np.ceil(np.log10(m.max()) * bins_per_decade + 1e-9)
        edges = np.arange(lo, hi + 1) / bins_per_decade
        n, _ = np.histogram(np.log10(m), bins=edges)
        ax.stairs(n * bins_per_decade, 10.0 ** edges)
        ax.set_xscale("log")
        ax.set_yscale("log")
    else:
        ax.text(0.5, 0.5, "no sinks", transform=ax.transAxes, ha="center")
    ax.set_xlabel("sink mass [Msun]")
    ax.set_ylabel("dN / dlog10 M")
    fig.suptitle(title or f"{os.path.basename(os.path.dirname(os.path.abspath(run.path)))}: {len(m)} sinks, "
                 f"{m.sum():.4g} Msun")
    return cf_stats.save_figure(fig, out)


def load(path):
    """Reads sinks.csv (or <path>/sinks.csv if path is a folder). Raises SinksError naming the file."""
    if os.path.isdir(path):
        path = os.path.join(path, "sinks.csv")
    if not os.path.exists(path):
        raise SinksError(f"cannot open sinks file '{path}': no such file "
                         "(a run writes it only when it has or can make sinks)")
    header, arr = cf_stats.read_table(path, "sinks", SinksError, "id")
    missing = [c for c in REQUIRED if c not in header]
    if missing:
        raise SinksError(f"sinks file '{path}': no column {', '.join(missing)} (not a cloudfall sinks.csv?)")
    ids = arr[:, header.index("id")].astype(np.int64)  # exact below 2^53
    sinks = {}
    for sink in np.unique(ids):
        rows = arr[ids == sink]
        sinks[int(sink)] = {h: rows[:, k] for k, h in enumerate(header)}
    units, source = cf_stats.run_units(os.path.dirname(os.path.abspath(path)))
    return SinkRun(path, header, sinks, units, source)


def plot(run, out, column="mass", log=False, title=None):
    if column not in run.columns:
        raise SinksError(f"sinks file '{run.path}': no column '{column}' (has {', '.join(run.columns)})")
    fig, ax = plt.subplots(figsize=(7, 5))
    msun = run.units["mass_g"] / MSUN_G
    for sink, s in sorted(run.sinks.items()):
        ax.plot(s["time"], s[column] * (msun if column == "mass" else 1.0), label=f"sink {sink}")
    ax.set_xlabel("t [tau]")
    ax.set_ylabel("mass [Msun]" if column == "mass" else f"{column} [code units]")
    if log:
        ax.set_yscale("log")
    top = ax.secondary_xaxis("top", functions=(lambda t: t * run.units["time_s"] / (1e6 * cf_stats.YEAR_S),
                                                lambda m: m * 1e6 * cf_stats.YEAR_S / run.units["time_s"]))
    top.set_xlabel("t [Myr]")
    if run.sinks:
        ax.legend(fontsize=8, ncol=2 if len(run.sinks) > 8 else 1)
    else:
        ax.text(0.5, 0.5, "no sinks", transform=ax.transAxes, ha="center")
    fig.suptitle(title or f"{os.path.basename(os.path.dirname(os.path.abspath(run.path)))}: {len(run.sinks)} sinks")
    return cf_stats.save_figure(fig, out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("sinks", help="sinks.csv, or the run folder holding it")
    p.add_argument("-o", "--output", help="PNG file (default: sinks.png beside sinks.csv)")
    p.add_argument("--column", default="mass", help="the column to plot against time (default: mass, in Msun)")
    p.add_argument("--log", action="store_true", help="logarithmic y axis")
    p.add_argument("--mass-function", action="store_true",
                   help="plot dN/dlog10 M of the sinks at the last row instead (the sink mass function)")
    a = p.parse_args(argv)
    try:
        run = load(a.sinks)
        out = a.output or os.path.join(os.path.dirname(os.path.abspath(run.path)),
                                       "sink_masses.png" if a.mass_function else "sinks.png")
        if a.mass_function:
            plot_mass_function(run, out)
        else:
            plot(run, out, a.column, a.log)
    except SinksError as e:
        return cf_stats.error_exit("cf_sinks", e)
    msun = run.units["mass_g"] / MSUN_G
    for sink, t, m in run.final_masses():
        print(f"sink {sink}: mass {m:.6g} code = {m * msun:.6g} Msun at t = {t:.6g}")
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
