#!/usr/bin/python3
"""Read a cloudfall run's stats.csv and the run's unit system (shared by cf_rho_max.py, cf_energy.py,
cf_sinks.py: also their CSV reading and PNG writing).

    import cf_stats
    st = cf_stats.load("out/run/stats.csv")     # or the run folder
    st["time"], st["rho_max"]                      # numpy arrays, code units
    st.units["density_g_cm3"]                      # from a snapshot's /Units or config.resolved.yaml

stats.csv has a header row: step,time,dt,e_kin,e_therm,e_pot,e_rad,e_tot,px,py,pz,lx,ly,lz,rho_max,
t_min,t_max,h_min,wall_s, then plugin metrics (names with dots, e.g. sph.h). The units come from
the first snapshot_*.h5 beside it (/Units), else from config.resolved.yaml (units.mass [Msun],
units.length [pc]), else the defaults M = 1e4 Msun, R = 12.6 pc.
"""

import csv
import glob
import math
import os
import sys

import numpy as np

G_CGS = 6.674e-8      # as sdk/include/cloudfall/units.hpp
MSUN_G = 1.989e33
PC_CM = 3.0857e18
YEAR_S = 3.15576e7
DEFAULT_MASS_MSUN = 1.0e4
DEFAULT_LENGTH_PC = 12.6


class StatsError(Exception):
    """A stats.csv that cannot be read, with the path in the message."""


def units_from_mass_length(mass_msun, length_pc):
    """cgs values of the code units for G = M = R = 1."""
    m = mass_msun * MSUN_G
    l = length_pc * PC_CM
    t = math.sqrt(l**3 / (G_CGS * m))
    return {"mass_g": m, "length_cm": l, "time_s": t, "velocity_cm_s": l / t,
            "density_g_cm3": m / l**3, "specific_energy_erg_g": (l / t) ** 2, "energy_erg": m * (l / t) ** 2}


def units_from_config_text(text):
    """(mass_msun, length_pc) from the 'units:' block of a resolved YAML configuration, or None."""
    mass = length = None
    in_units = False
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].rstrip()
        if not line.strip():
            continue
        indent = len(line) - len(line.lstrip())
        if indent == 0:
            in_units = line.strip() == "units:"
            continue
        if in_units and ":" in line:
            key, _, value = line.strip().partition(":")
            try:
                if key == "mass":
                    mass = float(value)
                elif key == "length":
                    length = float(value)
            except ValueError:
                pass
    if mass is None and length is None:
        return None
    return (mass if mass is not None else DEFAULT_MASS_MSUN, length if length is not None else DEFAULT_LENGTH_PC)


def run_units(run_dir):
    """Unit dictionary for a run folder, and where it came from."""
    snaps = sorted(glob.glob(os.path.join(run_dir, "snapshot_*.h5")))
    for s in snaps[:1]:
        try:
            import h5py
            with h5py.File(s, "r") as f:
                u = {k: float(np.asarray(v).item()) for k, v in f["Units"].attrs.items()}
            if "density_g_cm3" in u and "time_s" in u:
                return u, s
        except Exception:  # noqa: BLE001 - fall back to the configuration
            pass
    cfg = os.path.join(run_dir, "config.resolved.yaml")
    if os.path.isfile(cfg):
        with open(cfg, encoding="utf-8", errors="replace") as f:
            ml = units_from_config_text(f.read())
        if ml:
            return units_from_mass_length(*ml), cfg
    return units_from_mass_length(DEFAULT_MASS_MSUN, DEFAULT_LENGTH_PC), "defaults (1e4 Msun, 12.6 pc)"


class Stats:
    def __init__(self, path, columns, units, units_source):
        self.path = path
        self.columns = columns          # name -> float array
        self.units = units
        self.units_source = units_source

    def __getitem__(self, name):
        if name not in self.columns:
            raise StatsError(f"stats file '{self.path}': no column '{name}' "
                             f"(has {', '.join(self.columns)})")
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns

    def __len__(self):
        return len(self.columns.get("time", []))

    @property
    def label(self):
        d = os.path.dirname(os.path.abspath(self.path))
        return os.path.basename(d) or self.path


def from_columns(columns, path="<memory>", units=None):
    """A Stats object from a dictionary of arrays (tests, notebooks)."""
    cols = {k: np.asarray(v, dtype=float) for k, v in columns.items()}
    return Stats(path, cols, units or units_from_mass_length(DEFAULT_MASS_MSUN, DEFAULT_LENGTH_PC), "given")


def read_table(path, kind="stats", error=StatsError, key="time"):
    """The header and the rows (an N x columns float array) of one of a run's CSV tables
    (stats.csv, sinks.csv). A partial last line (a run killed mid-write) is left out; a missing or
    empty file, a header without the column `key` or any other malformed line raises `error`
    naming the file."""
    if not os.path.exists(path):
        raise error(f"cannot open {kind} file '{path}': no such file")
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError) as e:
        raise error(f"cannot read {kind} file '{path}': {e}") from None
    rows = [r for r in rows if r and any(c.strip() for c in r)]
    if not rows:
        raise error(f"{kind} file '{path}' is empty")
    header = [h.strip() for h in rows[0]]
    if key not in header:
        raise error(f"{kind} file '{path}': no header row with a '{key}' column (not a cloudfall {kind}.csv?)")
    data = []
    for lineno, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            if lineno == len(rows):   # a run killed mid-write leaves a partial last line
                break
            raise error(f"{kind} file '{path}', line {lineno}: {len(r)} fields, header has {len(header)}")
        try:
            data.append([float(c) if c.strip() else np.nan for c in r])
        except ValueError as e:
            raise error(f"{kind} file '{path}', line {lineno}: {e}") from None
    return header, np.array(data, dtype=float).reshape(-1, len(header))


def load(path, required=("time",)):
    """Reads stats.csv (or <path>/stats.csv if path is a folder). Raises StatsError naming the file."""
    if os.path.isdir(path):
        path = os.path.join(path, "stats.csv")
    header, arr = read_table(path)
    columns = {h: arr[:, i] for i, h in enumerate(header)}
    for name in required:
        if name not in columns:
            raise StatsError(f"stats file '{path}': no column '{name}'")
    units, source = run_units(os.path.dirname(os.path.abspath(path)))
    return Stats(path, columns, units, source)


def save_figure(fig, out):
    """Writes a finished matplotlib figure to the PNG `out` (tight layout, 110 dpi) and closes it."""
    import matplotlib.pyplot as plt
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def error_exit(prog, e):
    print(f"{prog}: error: {e}", file=sys.stderr)
    return 1
