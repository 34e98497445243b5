#!/usr/bin/python3
"""Particle projections and column-density maps of a cloudfall snapshot, as in ML91's figures.

    /usr/bin/python3 share/scripts/cf_project.py out/run/snapshot_0005.h5 -o picture.png
    /usr/bin/python3 share/scripts/cf_project.py out/run/snapshot_*.h5 --outdir pictures/

Each picture has four panels: the particles projected on x-y and x-z (ML91 Figs. 1, 4, 7, 9) and
the column density on x-y and x-z in Msun/pc^2 (ML91 Figs. 3, 5), with the time in code units
(tau) and in Myr. Positions are in code units (the cloud's initial radius R). Sink particles
(/PartType3) are drawn on every panel as white-edged stars, their area growing with their mass,
with a legend giving their count and total mass in Msun.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cf_snapshot  # noqa: E402

MSUN_G = 1.989e33
PC_CM = 3.0857e18


def column_density(a, b, mass, extent, bins, length_cm, mass_g):
    """Mass per area on a bins x bins grid, Msun/pc^2."""
    hist, ea, eb = np.histogram2d(a, b, bins=bins, range=[[-extent, extent], [-extent, extent]], weights=mass)
    cell = (ea[1] - ea[0]) * (eb[1] - eb[0])
    sigma = hist / cell * (mass_g / MSUN_G) / (length_cm / PC_CM) ** 2
    return sigma.T


def sink_markers(snap):
    """The sinks' positions, marker areas (points^2, growing as mass^(2/3) like a sphere's section)
    and the legend text ("2 sinks, 3.5 Msun"); None without sinks."""
    sinks = snap.sinks
    if not sinks.n:
        return None
    m = np.asarray(sinks["Masses"], dtype=float)
    mmax = m.max() if m.size and m.max() > 0 else 1.0
    area = 40.0 + 160.0 * (m / mmax) ** (2.0 / 3.0)
    msun = m.sum() * snap.units.get("mass_g", MSUN_G) / MSUN_G
    label = f"{sinks.n} sink{'s' if sinks.n != 1 else ''}, {msun:.4g} Msun"
    return np.asarray(sinks["Coordinates"], dtype=float).reshape(-1, 3), area, label


def draw_sinks(ax, markers, i, j):
    """The sinks on one panel: axes i, j of their positions."""
    if markers is None:
        return
    pos, area, label = markers
    ax.scatter(pos[:, i], pos[:, j], s=area, marker="*", c="gold", edgecolors="white", linewidths=0.8,
               zorder=5, label=label)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.6)


def plot(path, out, extent=None, bins=128, title=None):
    snap = cf_snapshot.load(path)
    pos = snap["Coordinates"]
    m = snap["Masses"]
    x, y, z = pos[:, 0], pos[:, 1], pos[:, 2]
    if extent is None:
        r = np.sqrt(x**2 + y**2 + z**2)
        extent = float(np.percentile(r, 99.5)) * 1.1 if len(r) else 1.0
        extent = max(extent, 1e-6)
    L = snap.units.get("length_cm", PC_CM)
    M = snap.units.get("mass_g", MSUN_G)
    fig, axes = plt.subplots(2, 2, figsize=(10, 10))
    size = max(0.05, min(2.0, 2.0e4 / max(len(x), 1)))
    sinks = sink_markers(snap)
    for ax, (a, b, la, lb), j in zip(axes[0], [(x, y, "x", "y"), (x, z, "x", "z")], (1, 2)):
        ax.scatter(a, b, s=size, c="k", linewidths=0)
        draw_sinks(ax, sinks, 0, j)
        ax.set_xlim(-extent, extent)
        ax.set_ylim(-extent, extent)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{la} [R]")
        ax.set_ylabel(f"{lb} [R]")
    for ax, (a, b, la, lb), j in zip(axes[1], [(x, y, "x", "y"), (x, z, "x", "z")], (1, 2)):
        sigma = column_density(a, b, m, extent, bins, L, M)
        positive = sigma[sigma > 0]
        vmin = positive.min() if positive.size else 1e-3
        im = ax.imshow(np.log10(np.maximum(sigma, vmin)), origin="lower", extent=[-extent, extent, -extent, extent],
                       cmap="inferno")
        ax.set_xlabel(f"{la} [R]")
        ax.set_ylabel(f"{lb} [R]")
        fig.colorbar(im, ax=ax, fraction=0.046, label="log10 column density [Msun/pc^2]")
        draw_sinks(ax, sinks, 0, j)
        ax.set_xlim(-extent, extent)
        ax.set_ylim(-extent, extent)
    t = snap.time
    t_myr = snap.time_s / (1e6 * cf_snapshot.YEAR_S) if snap.time_s is not None else float("nan")
    label = title or os.path.basename(path)
    fig.suptitle(f"{label}: t = {t:.4g} tau = {t_myr:.3g} Myr, N = {len(x)}")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("snapshots", nargs="+", help="snapshot files")
    p.add_argument("-o", "--output", help="PNG file (one snapshot only)")
    p.add_argument("--outdir", help="folder for one PNG per snapshot (default: beside each snapshot)")
    p.add_argument("--extent", type=float, help="half-width of the panels in code units (default: from the data)")
    p.add_argument("--bins", type=int, default=128, help="column-density grid cells per side")
    a = p.parse_args(argv)
    if a.output and len(a.snapshots) > 1:
        p.error("--output takes one snapshot; use --outdir for several")
    for s in a.snapshots:
        if a.output:
            out = a.output
        else:
            d = a.outdir or os.path.dirname(os.path.abspath(s))
            os.makedirs(d, exist_ok=True)
            out = os.path.join(d, os.path.splitext(os.path.basename(s))[0] + ".png")
        try:
            plot(s, out, a.extent, a.bins)
        except cf_snapshot.SnapshotError as e:
            print(f"cf_project: {e}", file=sys.stderr)
            return 1
        print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
