#!/usr/bin/python3
"""Plot the H2/CO cooling function Lambda(T) for several densities (ML91 sec. 4) to PNG.

    /usr/bin/python3 share/scripts/cf_cooling_curve.py -o cooling.png [--n 1,10,100,1e3,1e4] [--T 5:1e4:200]
    /usr/bin/python3 share/scripts/cf_cooling_curve.py --csv table.csv -o cooling.png   # from saved output

It runs `cloudfall tabulate h2_co --n ... --T ...` (the executable from --cloudfall, $CLOUDFALL,
build/bin/cloudfall or PATH) and draws Lambda (total and each process) and the cooling time.
Extra `--set h2_co.key=value` options are passed on (e.g. --set h2_co.cosmic_rays=true).
"""

import argparse
import csv
import io
import os
import shutil
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def find_cloudfall(given):
    here = os.path.dirname(os.path.abspath(__file__))
    for c in [given, os.environ.get("CLOUDFALL"), os.path.join(here, "..", "..", "build", "bin", "cloudfall"),
              os.path.join(here, "..", "..", "..", "bin", "cloudfall"), shutil.which("cloudfall")]:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    raise SystemExit("cf_cooling_curve: cannot find the cloudfall executable; pass --cloudfall PATH")


def read_table(text, source):
    rows = list(csv.DictReader(io.StringIO(text)))
    need = ["n_tot", "T", "lambda_total", "lambda_co", "lambda_h2_h2", "lambda_h2_h", "t_cool"]
    if not rows or any(k not in rows[0] for k in need):
        raise SystemExit(f"cf_cooling_curve: {source} is not a `cloudfall tabulate h2_co` table (columns {need})")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("-o", "--output", default="cooling_curve.png", help="PNG file")
    p.add_argument("--n", default="1,10,100,1e3,1e4", help="n_tot values [cm^-3] (list or lo:hi:count)")
    p.add_argument("--T", default="5:1e4:200", help="temperatures [K] (list or lo:hi:count)")
    p.add_argument("--set", action="append", default=[], help="h2_co.key=value passed to cloudfall tabulate")
    p.add_argument("--csv", help="read this table instead of running cloudfall")
    p.add_argument("--cloudfall", help="path of the cloudfall executable")
    a = p.parse_args(argv)
    if a.csv:
        try:
            text = open(a.csv).read()
        except OSError as e:
            raise SystemExit(f"cf_cooling_curve: cannot read {a.csv}: {e.strerror}")
        table = read_table(text, a.csv)
    else:
        cmd = [find_cloudfall(a.cloudfall), "tabulate", "h2_co", "--n", a.n, "--T", a.T]
        for s in a.set:
            cmd += ["--set", s]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"cf_cooling_curve: {' '.join(cmd)} failed:\n{r.stderr}")
        table = read_table(r.stdout, "cloudfall tabulate")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    for n in np.unique(table["n_tot"]):
        sel = table["n_tot"] == n
        T = table["T"][sel]
        line, = ax1.loglog(T, np.where(table["lambda_total"][sel] > 0, table["lambda_total"][sel], np.nan),
                           label=f"n = {n:g} cm$^{{-3}}$")
        c = line.get_color()
        for key, style in [("lambda_co", ":"), ("lambda_h2_h2", "--"), ("lambda_h2_h", "-.")]:
            v = table[key][sel]
            ax1.loglog(T, np.where(v > 0, v, np.nan), style, color=c, lw=0.8)
        tc = table["t_cool"][sel]
        ax2.loglog(T, np.where(np.isfinite(tc), tc, np.nan), color=c, label=f"n = {n:g}")
    total = table["lambda_total"][table["lambda_total"] > 0]
    if total.size:
        ax1.set_ylim(total.min() / 10, total.max() * 10)  # the H2-H term falls to 1e-170 at low T
    ax1.set_xlabel("T [K]")
    ax1.set_ylabel(r"$\Lambda$ [erg cm$^{-3}$ s$^{-1}$]  (solid total, : CO, -- H$_2$-H$_2$, -. H$_2$-H)")
    ax1.legend(fontsize=8)
    ax1.set_title("H2 + CO cooling (ML91 sec. 4, HM79)")
    ax2.set_xlabel("T [K]")
    ax2.set_ylabel(r"$t_{cool} = \rho u / \Lambda$ [yr]")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
