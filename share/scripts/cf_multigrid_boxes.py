#!/usr/bin/python3
"""Draw the two multigrid boxes (ML91 sec. 6) over the particles of a snapshot: the coarse cube
(cell 2H) with the multipole boundary, and the snug fine box (cell H) inside it.

    /usr/bin/python3 share/scripts/cf_multigrid_boxes.py RUN_DIR [--snapshot N] -o boxes.png

The geometry comes from the `gravity.*` columns the multigrid plugin writes to stats.csv (fine box
origin and vertex counts, cell width H, coarse cube origin and vertex count), taken from the row
closest in time to the snapshot.
"""

import argparse
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cf_snapshot  # noqa: E402
import cf_stats  # noqa: E402

NEED = ["gravity.H", "gravity.fine_x0", "gravity.fine_y0", "gravity.fine_z0", "gravity.fine_nx", "gravity.fine_ny",
        "gravity.fine_nz", "gravity.coarse_x0", "gravity.coarse_y0", "gravity.coarse_z0", "gravity.coarse_vertices"]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run", help="run folder (stats.csv and snapshot_*.h5 of a run with gravity: multigrid)")
    p.add_argument("--snapshot", type=int, help="snapshot index (default: the last)")
    p.add_argument("-o", "--output", default="multigrid_boxes.png")
    a = p.parse_args(argv)
    try:
        stats = cf_stats.load(a.run)
        for k in NEED:
            if k not in stats:
                raise cf_stats.StatsError(f"{stats.path}: no column '{k}' (was the run made with gravity: multigrid?)")
        snaps = sorted(glob.glob(os.path.join(a.run, "snapshot_*.h5")))
        if not snaps:
            raise cf_stats.StatsError(f"{a.run}: no snapshot_*.h5")
        path = snaps[-1] if a.snapshot is None else os.path.join(a.run, f"snapshot_{a.snapshot:04d}.h5")
        snap = cf_snapshot.load(path)
    except (cf_stats.StatsError, cf_snapshot.SnapshotError) as e:
        print(f"cf_multigrid_boxes: {e}", file=sys.stderr)
        return 1
    k = int(np.argmin(np.abs(stats["time"] - snap.time)))
    H = stats["gravity.H"][k]
    f0 = np.array([stats["gravity.fine_x0"][k], stats["gravity.fine_y0"][k], stats["gravity.fine_z0"][k]])
    fn = np.array([stats["gravity.fine_nx"][k], stats["gravity.fine_ny"][k], stats["gravity.fine_nz"][k]])
    c0 = np.array([stats["gravity.coarse_x0"][k], stats["gravity.coarse_y0"][k], stats["gravity.coarse_z0"][k]])
    cn = stats["gravity.coarse_vertices"][k]
    fl = (fn - 1) * H            # fine box edge lengths
    cl = (cn - 1) * 2 * H        # coarse cube edge length
    pos = snap["Coordinates"]
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    for ax, (i, j) in zip(axes, [(0, 1), (0, 2)]):
        ax.scatter(pos[:, i], pos[:, j], s=0.3, c="k", linewidths=0)
        ax.add_patch(patches.Rectangle((c0[i], c0[j]), cl, cl, fill=False, ec="tab:blue", lw=1.5,
                                       label=f"coarse cube {int(cn)}^3 vertices, cell 2H"))
        ax.add_patch(patches.Rectangle((f0[i], f0[j]), fl[i], fl[j], fill=False, ec="tab:red", lw=1.5,
                                       label=f"snug fine box {int(fn[0])}x{int(fn[1])}x{int(fn[2])} vertices, cell H"))
        for g in np.arange(fn[j]):  # the fine grid lines along one axis, to show the cell size
            ax.plot([f0[i], f0[i] + fl[i]], [f0[j] + g * H] * 2, color="tab:red", lw=0.15, alpha=0.5)
        pad = 0.05 * cl
        ax.set_xlim(c0[i] - pad, c0[i] + cl + pad)
        ax.set_ylim(c0[j] - pad, c0[j] + cl + pad)
        ax.set_aspect("equal")
        ax.set_xlabel("xyz"[i] + " [R]")
        ax.set_ylabel("xyz"[j] + " [R]")
    axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle(f"multigrid boxes at t = {snap.time:.3g}: H = {H:.4g} R, {int(np.prod(fn - 1))} fine cells")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
