#!/usr/bin/python3
"""Profiles of a cloudfall snapshot, as ML91 Figs. 10-12 (the smooth cooling sphere, section 10.3).

    cf_profiles.py axis-temperature SNAP [--radius 0.1]        temperature against z on the axis (Fig. 10)
    cf_profiles.py velocity-slice   SNAP [--slab 0.05]         velocity field in the x-z plane   (Fig. 11)
    cf_profiles.py rotation         SNAP [--fit-min 0.25]      v_r and Omega against radius     (Fig. 12)

Lengths and velocities are in code units (R, (GM/R)^1/2); Omega is in 1/tau. The rotation axis is z
and the centre is the centre of mass (--centre x,y,z for another; velocities are relative to the
centre-of-mass velocity unless --no-com-velocity). Cylindrical radius varpi = (x^2 + y^2)^1/2,
v_r = (x v_x + y v_y)/varpi, v_phi = (x v_y - y v_x)/varpi, Omega = v_phi/varpi.

`rotation` fits Omega = A varpi^p by least squares in log-log to the mass-weighted mean Omega in
logarithmic radius bins over --fit-min < varpi < --fit-max, prints p and A, and also A1 = the median
of Omega varpi over the range (the amplitude if p = -1; ML91: Omega ~ 1/varpi for the cooling sphere
beyond 0.25, ~ 0.5/varpi for the isothermal one beyond 0.5).

Each subcommand writes a PNG (-o, default <snapshot>_<subcommand>.png beside the snapshot) and,
with --csv FILE, the binned profile as CSV.
"""

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cf_snapshot  # noqa: E402


def _pyplot():
    """matplotlib.pyplot with the Agg backend, imported on first use (keeps --help and errors fast)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


class ProfileError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Importable pieces (arrays in, arrays out)

def centre_of(pos, mass, centre=None):
    """The centre: `centre` (3 numbers) if given, else the centre of mass."""
    if centre is not None:
        return np.asarray(centre, dtype=float)
    return np.average(pos, axis=0, weights=mass) if len(pos) else np.zeros(3)


def relative(snap, centre=None, com_velocity=True):
    """(positions, velocities, masses) relative to the centre (and its centre-of-mass velocity)."""
    pos = np.asarray(snap["Coordinates"], dtype=float)
    m = np.asarray(snap["Masses"], dtype=float)
    c = centre_of(pos, m, centre)
    vel = np.asarray(snap["Velocities"], dtype=float)
    if com_velocity and len(m):
        vel = vel - np.average(vel, axis=0, weights=m)
    return pos - c, vel, m


def cylindrical(pos, vel):
    """(varpi, v_r, v_phi, Omega) about the z axis; varpi = 0 gives v_r = v_phi = Omega = 0."""
    x, y = pos[:, 0], pos[:, 1]
    vx, vy = vel[:, 0], vel[:, 1]
    w = np.hypot(x, y)
    safe = np.where(w > 0, w, 1.0)
    vr = np.where(w > 0, (x * vx + y * vy) / safe, 0.0)
    vphi = np.where(w > 0, (x * vy - y * vx) / safe, 0.0)
    omega = np.where(w > 0, vphi / safe, 0.0)
    return w, vr, vphi, omega


def binned(x, y, weights=None, bins=30, log=False, lo=None, hi=None):
    """Weighted mean, median and count of y in bins of x: (centres, mean, median, count)."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    w = np.ones_like(x) if weights is None else np.asarray(weights, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if log:
        ok &= x > 0
    x, y, w = x[ok], y[ok], w[ok]
    if x.size == 0:
        return np.array([]), np.array([]), np.array([]), np.array([], int)
    lo = np.min(x) if lo is None else lo
    hi = np.max(x) if hi is None else hi
    if hi <= lo:
        hi = lo + 1e-12 + abs(lo) * 1e-9
    edges = np.geomspace(max(lo, 1e-12), hi, bins + 1) if log else np.linspace(lo, hi, bins + 1)
    idx = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, bins - 1)
    inside = (x >= edges[0]) & (x <= edges[-1])
    idx, x, y, w = idx[inside], x[inside], y[inside], w[inside]
    count = np.bincount(idx, minlength=bins)
    sw = np.bincount(idx, weights=w, minlength=bins)
    swy = np.bincount(idx, weights=w * y, minlength=bins)
    mean = np.where(sw > 0, swy / np.where(sw > 0, sw, 1), np.nan)
    median = np.full(bins, np.nan)
    order = np.lexsort((y, idx))
    ys, ids = y[order], idx[order]
    starts = np.searchsorted(ids, np.arange(bins))
    for b in range(bins):
        if count[b]:
            median[b] = np.median(ys[starts[b]:starts[b] + count[b]])
    centres = np.sqrt(edges[:-1] * edges[1:]) if log else 0.5 * (edges[:-1] + edges[1:])
    return centres, mean, median, count


def fit_power_law(varpi, omega, mass=None, rmin=0.25, rmax=None, bins=20, min_count=5):
    """Fits Omega = A varpi^p over rmin < varpi < rmax. Returns a dict: p, A, A1 (median Omega varpi,
    the amplitude for p = -1), n (particles in range), bins (used), and the binned arrays (r, omega)."""
    varpi = np.asarray(varpi, float)
    omega = np.asarray(omega, float)
    m = np.ones_like(varpi) if mass is None else np.asarray(mass, float)
    sel = varpi > rmin
    if rmax is not None:
        sel &= varpi < rmax
    n = int(sel.sum())
    out = {"p": np.nan, "A": np.nan, "A1": np.nan, "n": n, "bins": 0, "r": np.array([]), "omega": np.array([]),
           "rmin": rmin, "rmax": rmax if rmax is not None else (float(varpi[sel].max()) if n else np.nan)}
    if n < 2:
        return out
    out["A1"] = float(np.median(omega[sel] * varpi[sel]))
    r, mean, _, count = binned(varpi[sel], omega[sel], m[sel], bins=bins, log=True,
                               lo=max(rmin, varpi[sel].min()), hi=varpi[sel].max())
    good = (count >= min_count) & np.isfinite(mean) & (mean > 0)
    if good.sum() < 2:
        good = (count >= 1) & np.isfinite(mean) & (mean > 0)
    out["r"], out["omega"], out["bins"] = r[good], mean[good], int(good.sum())
    if good.sum() >= 2:
        wts = np.sqrt(count[good].astype(float))
        p, lna = np.polyfit(np.log(r[good]), np.log(mean[good]), 1, w=wts)
        out["p"], out["A"] = float(p), float(np.exp(lna))
    return out


def axis_sample(pos, radius):
    """Mask of particles within the cylinder varpi < radius about the z axis."""
    return np.hypot(pos[:, 0], pos[:, 1]) < radius


def slab_sample(pos, slab):
    """Mask of particles in the slice |y| < slab."""
    return np.abs(pos[:, 1]) < slab


# ---------------------------------------------------------------------------------------------
# Plots

def _label(snap):
    t_myr = snap.time_s / (1e6 * cf_snapshot.YEAR_S) if "time_s" in snap.units else float("nan")
    return f"{os.path.basename(snap.path)}: t = {snap.time:.4g} τ = {t_myr:.3g} Myr, N = {snap.n}"


def _write_csv(path, header, columns):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    np.savetxt(path, np.column_stack(columns), delimiter=",", header=",".join(header), comments="", fmt="%.8g")


def axis_temperature(snap, out, radius=0.1, centre=None, bins=40, log=False, csv=None):
    plt = _pyplot()
    if "Temperature" not in snap:
        raise ProfileError(f"snapshot '{snap.path}': no Temperature dataset")
    pos, _, m = relative(snap, centre)
    sel = axis_sample(pos, radius)
    z = pos[sel, 2]
    T = np.asarray(snap["Temperature"], float)[sel]
    if sel.sum() == 0:
        raise ProfileError(f"snapshot '{snap.path}': no particles within varpi < {radius} of the axis")
    zc, mean, median, count = binned(z, T, m[sel], bins=bins)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.scatter(z, T, s=4, c="0.4", linewidths=0, label=f"particles, ϖ < {radius:g} R ({sel.sum()})")
    good = count > 0
    ax.plot(zc[good], median[good], "r-", lw=1.5, label="median in z bins")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("z [R]")
    ax.set_ylabel("T [K]")
    ax.grid(True, alpha=0.25)
    ax.legend(fontsize=9)
    ax.set_title("temperature along the rotation axis (ML91 Fig. 10)\n" + _label(snap), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    if csv:
        _write_csv(csv, ["z", "T_mean", "T_median", "count"], [zc, mean, median, count])
    return {"n": int(sel.sum()), "T_min": float(T.min()), "T_max": float(T.max()),
            "T_centre": float(np.median(T[np.abs(z) <= np.percentile(np.abs(z), 10)])) if len(z) else np.nan}


def velocity_slice(snap, out, slab=0.05, centre=None, extent=None, grid=0, max_arrows=4000, csv=None, seed=1):
    plt = _pyplot()
    pos, vel, m = relative(snap, centre)
    sel = slab_sample(pos, slab)
    if sel.sum() == 0:
        raise ProfileError(f"snapshot '{snap.path}': no particles in the slab |y| < {slab}")
    x, z = pos[sel, 0], pos[sel, 2]
    vx, vz = vel[sel, 0], vel[sel, 2]
    if extent is None:
        extent = max(float(np.percentile(np.hypot(x, z), 99.5)) * 1.05, 1e-6)
    colour = np.asarray(snap["Temperature"], float)[sel] if "Temperature" in snap else np.hypot(vx, vz)
    clabel = "T [K]" if "Temperature" in snap else "|v| [code]"
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    if grid and grid > 0:
        edges = np.linspace(-extent, extent, grid + 1)
        H, _, _ = np.histogram2d(x, z, bins=[edges, edges], weights=m[sel])
        Hx, _, _ = np.histogram2d(x, z, bins=[edges, edges], weights=m[sel] * vx)
        Hz, _, _ = np.histogram2d(x, z, bins=[edges, edges], weights=m[sel] * vz)
        c = 0.5 * (edges[:-1] + edges[1:])
        X, Z = np.meshgrid(c, c, indexing="ij")
        ok = H > 0
        U, W = Hx[ok] / H[ok], Hz[ok] / H[ok]
        q = ax.quiver(X[ok], Z[ok], U, W, np.hypot(U, W), cmap="viridis", angles="xy")
        fig.colorbar(q, ax=ax, label="|v| [code]")
        px, pz, pu, pw = X[ok], Z[ok], U, W
    else:
        idx = np.arange(len(x))
        if len(idx) > max_arrows:
            idx = np.random.default_rng(seed).choice(idx, max_arrows, replace=False)
        q = ax.quiver(x[idx], z[idx], vx[idx], vz[idx], colour[idx], cmap="coolwarm", angles="xy", width=0.002)
        fig.colorbar(q, ax=ax, label=clabel)
        px, pz, pu, pw = x[idx], z[idx], vx[idx], vz[idx]
    vref = float(np.percentile(np.hypot(vx, vz), 90)) if len(vx) else 0.0
    if vref > 0:
        ax.quiverkey(q, 0.9, 0.04, vref, f"{vref:.2g} (GM/R)^½", labelpos="W", coordinates="axes",
                     fontproperties={"size": 8})
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_aspect("equal")
    ax.set_xlabel("x [R]")
    ax.set_ylabel("z [R]")
    ax.set_title(f"velocity in the x-z slice |y| < {slab:g} (ML91 Fig. 11)\n" + _label(snap), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    if csv:
        _write_csv(csv, ["x", "z", "vx", "vz"], [px, pz, pu, pw])
    return {"n": int(sel.sum()), "v_max": float(np.max(np.hypot(vx, vz)))}


def rotation(snap, out, centre=None, fit_min=0.25, fit_max=None, zmax=None, bins=30, csv=None):
    plt = _pyplot()
    pos, vel, m = relative(snap, centre)
    sel = np.ones(len(m), bool) if zmax is None else np.abs(pos[:, 2]) < zmax
    if sel.sum() == 0:
        raise ProfileError(f"snapshot '{snap.path}': no particles selected")
    w, vr, _, om = cylindrical(pos[sel], vel[sel])
    ms = m[sel]
    fit = fit_power_law(w, om, ms, rmin=fit_min, rmax=fit_max)
    pos_w = w[w > 0]
    lo = max(float(pos_w.min()) if pos_w.size else 1e-3, 1e-3 * float(w.max() or 1))
    rc, vr_mean, _, cnt = binned(w, vr, ms, bins=bins, log=True, lo=lo, hi=float(w.max()))
    _, om_mean, _, _ = binned(w, om, ms, bins=bins, log=True, lo=lo, hi=float(w.max()))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 8), sharex=True)
    size = max(0.3, min(3.0, 2e4 / max(len(w), 1)))
    a1.scatter(w, vr, s=size, c="0.5", linewidths=0)
    good = cnt > 0
    a1.plot(rc[good], vr_mean[good], "r-", lw=1.5, label="mass-weighted mean")
    a1.axhline(0, color="k", lw=0.6)
    a1.set_ylabel("v_r [(GM/R)^½]")
    a1.legend(fontsize=9)
    a1.grid(True, alpha=0.25)
    a2.scatter(w[om > 0], om[om > 0], s=size, c="0.5", linewidths=0)
    g2 = good & (om_mean > 0)
    a2.plot(rc[g2], om_mean[g2], "r-", lw=1.5, label="mass-weighted mean")
    if np.isfinite(fit["p"]):
        rr = np.geomspace(fit["rmin"], fit["rmax"], 50)
        a2.plot(rr, fit["A"] * rr ** fit["p"], "b--", lw=1.5,
                label=f"fit Ω = {fit['A']:.3g} ϖ^{fit['p']:.3f} (ϖ > {fit['rmin']:g})")
    if np.isfinite(fit["A1"]):
        rr = np.geomspace(fit["rmin"], fit["rmax"], 50)
        a2.plot(rr, fit["A1"] / rr, "g:", lw=1.2, label=f"Ω = {fit['A1']:.3g}/ϖ")
    a2.set_xscale("log")
    a2.set_yscale("log")
    a2.set_xlabel("ϖ [R]")
    a2.set_ylabel("Ω [1/τ]")
    a2.legend(fontsize=8)
    a2.grid(True, which="both", alpha=0.25)
    a1.set_title("radial velocity and angular velocity (ML91 Fig. 12)\n" + _label(snap), fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    if csv:
        _write_csv(csv, ["varpi", "v_r_mean", "omega_mean", "count"], [rc, vr_mean, om_mean, cnt])
    return fit


# ---------------------------------------------------------------------------------------------

def _centre(text):
    if text is None or text == "com":
        return None
    try:
        c = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--centre wants x,y,z or 'com', not '{text}'") from None
    if len(c) != 3:
        raise argparse.ArgumentTypeError(f"--centre wants three numbers, not '{text}'")
    return c


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("snapshot", help="snapshot_NNNN.h5")
    common.add_argument("-o", "--output", help="PNG file (default: <snapshot>_<command>.png beside the snapshot)")
    common.add_argument("--centre", type=_centre, default=None, help="x,y,z in code units, or 'com' (default)")
    common.add_argument("--csv", help="also write the binned profile to this CSV file")
    s1 = sub.add_parser("axis-temperature", parents=[common], help="temperature against z along the axis (Fig. 10)")
    s1.add_argument("--radius", type=float, default=0.1, help="cylinder radius about the z axis [R] (default 0.1)")
    s1.add_argument("--bins", type=int, default=40, help="z bins for the median curve (default 40)")
    s1.add_argument("--log", action="store_true", help="logarithmic temperature axis")
    s2 = sub.add_parser("velocity-slice", parents=[common], help="velocity field in the x-z slice (Fig. 11)")
    s2.add_argument("--slab", type=float, default=0.05, help="half-thickness of the slice |y| < slab [R] (default 0.05)")
    s2.add_argument("--extent", type=float, help="half-width of the panel [R] (default: from the data)")
    s2.add_argument("--grid", type=int, default=0,
                    help="average velocities on a GRID x GRID mesh (default 0: one arrow per particle)")
    s2.add_argument("--max-arrows", type=int, default=4000, help="particle arrows drawn at most (default 4000)")
    s3 = sub.add_parser("rotation", parents=[common], help="v_r and Omega against cylindrical radius (Fig. 12)")
    s3.add_argument("--fit-min", type=float, default=0.25, help="fit Omega ~ varpi^p for varpi > this [R] (0.25)")
    s3.add_argument("--fit-max", type=float, help="... and varpi < this [R] (default: all)")
    s3.add_argument("--zmax", type=float, help="only particles with |z| < zmax [R] (default: all)")
    s3.add_argument("--bins", type=int, default=30, help="radius bins (default 30)")
    a = p.parse_args(argv)
    if not a.command:
        p.print_help(sys.stderr)
        return 2
    try:
        snap = cf_snapshot.load(a.snapshot)
        for need in ("Coordinates", "Velocities", "Masses"):
            if need not in snap:
                raise ProfileError(f"snapshot '{a.snapshot}': no {need} dataset")
        out = a.output or os.path.splitext(a.snapshot)[0] + "_" + a.command.replace("-", "_") + ".png"
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        if a.command == "axis-temperature":
            r = axis_temperature(snap, out, a.radius, a.centre, a.bins, a.log, a.csv)
            print(f"{a.snapshot}: {r['n']} particles within varpi < {a.radius:g}; "
                  f"T = {r['T_min']:.4g} .. {r['T_max']:.4g} K, near the midplane {r['T_centre']:.4g} K")
        elif a.command == "velocity-slice":
            r = velocity_slice(snap, out, a.slab, a.centre, a.extent, a.grid, a.max_arrows, a.csv)
            print(f"{a.snapshot}: {r['n']} particles in |y| < {a.slab:g}; max in-plane speed {r['v_max']:.4g}")
        else:
            f = rotation(snap, out, a.centre, a.fit_min, a.fit_max, a.zmax, a.bins, a.csv)
            rng = f"{f['rmin']:g} < varpi < {f['rmax']:.4g}"
            print(f"{a.snapshot}: t = {snap.time:.4g}; fit over {rng} ({f['n']} particles, {f['bins']} bins): "
                  f"Omega = {f['A']:.4g} * varpi^{f['p']:.4f}; with p = -1: Omega = {f['A1']:.4g} / varpi")
    except (cf_snapshot.SnapshotError, ProfileError) as e:
        print(f"cf_profiles: error: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"cf_profiles: error: '{a.snapshot}': {e}", file=sys.stderr)
        return 1
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
