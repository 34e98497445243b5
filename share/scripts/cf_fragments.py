#!/usr/bin/python3
"""Fragment finder for cloudfall snapshots: dense particles linked by friends-of-friends.

    cf_fragments.py out/cool/snapshot_*.h5 --outdir out/cool/fragments --threshold-factor 100 --bound

1. Candidates: particles with Density above a threshold: --threshold RHO (code units, M/R^3) or
   --threshold-factor F (RHO = F x 3/(4 pi), the initial mean density of the ML91 sphere; default
   F = 100).
2. Links: two candidates are friends when their separation is below b x the larger of their two
   SmoothingLengths (each links every candidate within b h_i of it; --b, default 1), or below a
   fixed --linking-length L (code units). Groups are the connected sets (friends-of-friends).
3. Groups with fewer than --min-members (default 20; 2 x hydro.neighbours is the usual resolution
   criterion) are dropped.
4. For each group: kinetic energy about its centre of mass, thermal energy sum(m u) (InternalEnergy)
   and the gravitational self-energy W = -G sum_{i<j} m_i m_j / (r_ij^2 + eps^2)^1/2 by direct
   pair sum (eps = --softening, default 0); groups larger than --max-direct (default 4000) use a
   random subsample of that size, scaled to the whole group (grav_method = sampled). bound = 1 when
   E_kin + E_therm < |W|. With --bound only bound groups are kept.

Writes DIR/fragments_NNNN.csv per snapshot (id, members, mass [code, Msun], centre of mass x,y,z,
its velocity, radius (mass-weighted rms distance from the centre), radius_max, mean density
(mass-weighted mean of Density; code and g/cm^3), peak density, e_kin, e_therm, e_grav,
virial = (e_kin + e_therm)/|e_grav|, bound, grav_method), DIR/fragments_summary.csv (snapshot,
time, count, count_bound, largest mass, mass in fragments) and DIR/fragments_summary.png; with
--maps also DIR/fragments_NNNN.png (x-y and x-z positions, fragments coloured). Groups are ordered
by mass, largest first.

Uses scipy.spatial.cKDTree when scipy imports, else a pure numpy cell grid (--engine numpy forces it).
"""

import argparse
import csv
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cf_snapshot  # noqa: E402

try:
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree
    HAVE_SCIPY = True
except Exception:  # noqa: BLE001 - any failure means "no scipy"
    HAVE_SCIPY = False

RHO0 = 3.0 / (4.0 * math.pi)
MSUN_G = 1.989e33

CATALOGUE_COLUMNS = ["id", "members", "mass", "mass_msun", "x", "y", "z", "vx", "vy", "vz", "radius",
                     "radius_max", "mean_density", "mean_density_g_cm3", "max_density", "e_kin", "e_therm",
                     "e_grav", "virial", "bound", "grav_method"]


class FragmentError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# Friends-of-friends

def _pairs_numpy(pos, link_radius, chunk=2_000_000):
    """Candidate pairs (i < j) with separation < max(link_radius[i], link_radius[j]), on a cell grid
    of cell size max(link_radius). Pure numpy."""
    n = len(pos)
    if n < 2:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    cell = float(np.max(link_radius))
    if not cell > 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    lo = pos.min(axis=0)
    ijk = np.floor((pos - lo) / cell).astype(np.int64)
    dims = ijk.max(axis=0) + 3
    ijk += 1
    key = (ijk[:, 0] * dims[1] + ijk[:, 1]) * dims[2] + ijk[:, 2]
    order = np.argsort(key, kind="stable")
    skey = key[order]
    ukeys, starts, counts = np.unique(skey, return_index=True, return_counts=True)
    out_i, out_j = [], []
    offsets = [(dx, dy, dz) for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)]
    offsets = [o for o in offsets if o > (0, 0, 0)] + [(0, 0, 0)]   # 13 half-space neighbours + self
    r2 = link_radius**2
    for dx, dy, dz in offsets:
        dkey = (dx * dims[1] + dy) * dims[2] + dz
        target = ukeys + dkey
        loc = np.searchsorted(ukeys, target)
        loc = np.minimum(loc, len(ukeys) - 1)
        has = ukeys[loc] == target
        ca = np.nonzero(has)[0]          # cell index A
        cb = loc[has]                    # neighbour cell index B
        na, nb = counts[ca], counts[cb]
        npair = na * nb
        if npair.sum() == 0:
            continue
        # process the cell pairs in chunks of at most `chunk` particle pairs
        csum = np.cumsum(npair)
        bounds = np.searchsorted(csum, np.arange(chunk, csum[-1] + chunk, chunk), side="left")
        s = 0
        for e in list(bounds) + [len(ca) - 1]:
            e = min(int(e) + 1, len(ca))
            if e <= s:
                continue
            a_, b_ = ca[s:e], cb[s:e]
            na_, nb_, np_ = counts[a_], counts[b_], npair[s:e]
            tot = int(np_.sum())
            s = e
            if tot == 0:
                continue
            pair_cell = np.repeat(np.arange(len(a_)), np_)
            first = np.cumsum(np_) - np_
            k = np.arange(tot) - first[pair_cell]
            ia = starts[a_][pair_cell] + k // nb_[pair_cell]
            ib = starts[b_][pair_cell] + k % nb_[pair_cell]
            i, j = order[ia], order[ib]
            if (dx, dy, dz) == (0, 0, 0):
                keep = i < j
                i, j = i[keep], j[keep]
            d2 = np.sum((pos[i] - pos[j]) ** 2, axis=1)
            keep = d2 < np.maximum(r2[i], r2[j])
            out_i.append(i[keep])
            out_j.append(j[keep])
    if not out_i:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    return np.concatenate(out_i), np.concatenate(out_j)


def _pairs_scipy(pos, link_radius):
    """Pairs with separation < max(link_radius[i], link_radius[j]) by cKDTree. The particles are
    sorted into factor-2 levels of link_radius; the level-L particles are paired with those of level
    <= L at the level's largest radius and cut at their own radius, so a wide range of smoothing
    lengths costs no more than a narrow one."""
    if np.all(link_radius == link_radius[0]):
        p = cKDTree(pos).query_pairs(float(link_radius[0]), output_type="ndarray")
        return p[:, 0].astype(np.int64), p[:, 1].astype(np.int64)
    lo = float(link_radius.min())
    level = np.floor(np.log2(link_radius / lo)).astype(np.int64) if lo > 0 else np.zeros(len(pos), np.int64)
    out_i, out_j = [], []
    for L in np.unique(level):
        here = np.nonzero(level == L)[0]
        below = np.nonzero(level < L)[0]
        r_up = float(link_radius[here].max())
        tree = cKDTree(pos[here])
        p = tree.query_pairs(r_up, output_type="ndarray")       # within the level
        if len(p):
            i, j = here[p[:, 0]], here[p[:, 1]]
            d2 = np.sum((pos[i] - pos[j]) ** 2, axis=1)
            keep = d2 < np.maximum(link_radius[i], link_radius[j]) ** 2
            out_i.append(i[keep])
            out_j.append(j[keep])
        if len(below):                                          # with the smaller levels
            d = tree.sparse_distance_matrix(cKDTree(pos[below]), r_up, output_type="ndarray")
            i, j = here[d["i"]], below[d["j"]]
            keep = d["v"] < link_radius[i]
            out_i.append(i[keep])
            out_j.append(j[keep])
    if not out_i:
        return np.empty(0, np.int64), np.empty(0, np.int64)
    return np.concatenate(out_i), np.concatenate(out_j)


def _components_numpy(n, i, j):
    """Connected-component labels (0..k-1) from edges, by min-label hooking with pointer jumping."""
    label = np.arange(n, dtype=np.int64)
    if len(i):
        while True:
            li, lj = label[i], label[j]
            diff = li != lj
            if not diff.any():
                break
            li, lj = li[diff], lj[diff]
            lo, hi = np.minimum(li, lj), np.maximum(li, lj)
            np.minimum.at(label, hi, lo)
            while True:                       # pointer jumping to the roots
                nxt = label[label]
                if np.array_equal(nxt, label):
                    break
                label = nxt
    _, lab = np.unique(label, return_inverse=True)
    return lab


def friends_of_friends(pos, link_radius, engine="auto"):
    """Group labels (0..k-1, one per particle) for friends-of-friends linking: i and j are friends when
    |r_i - r_j| < max(link_radius[i], link_radius[j]). `link_radius`: scalar or per-particle array."""
    pos = np.ascontiguousarray(pos, dtype=float)
    n = len(pos)
    lr = np.broadcast_to(np.asarray(link_radius, dtype=float), (n,)).copy()
    if n == 0:
        return np.empty(0, np.int64)
    use_scipy = HAVE_SCIPY if engine == "auto" else engine == "scipy"
    if use_scipy and not HAVE_SCIPY:
        raise FragmentError("--engine scipy: scipy does not import")
    if use_scipy:
        i, j = _pairs_scipy(pos, lr)
        if len(i) == 0:
            return np.arange(n, dtype=np.int64)
        g = coo_matrix((np.ones(len(i), dtype=np.int8), (i, j)), shape=(n, n))
        _, lab = connected_components(g, directed=False)
        return lab.astype(np.int64)
    i, j = _pairs_numpy(pos, lr)
    return _components_numpy(n, i, j)


# ---------------------------------------------------------------------------------------------
# Energies

def gravitational_energy(pos, mass, softening=0.0, G=1.0, max_direct=4000, rng=None, block=1024):
    """(W, method): -G sum_{i<j} m_i m_j / (r^2 + eps^2)^1/2, direct; above max_direct members from a
    random subsample, scaled by (M^2 - sum m^2) / (M_s^2 - sum m_s^2)."""
    pos = np.asarray(pos, float)
    mass = np.asarray(mass, float)
    n = len(mass)
    if n < 2:
        return 0.0, "direct"
    method = "direct"
    scale = 1.0
    if n > max_direct:
        rng = rng or np.random.default_rng(12345)
        idx = rng.choice(n, max_direct, replace=False)
        full = mass.sum() ** 2 - np.sum(mass**2)
        pos, mass = pos[idx], mass[idx]
        sub = mass.sum() ** 2 - np.sum(mass**2)
        scale = full / sub if sub > 0 else 0.0
        method = "sampled"
    eps2 = softening**2
    tiny = 1e-300
    total = 0.0
    for s in range(0, len(mass), block):
        e = min(s + block, len(mass))
        d2 = np.sum((pos[s:e, None, :] - pos[None, :, :]) ** 2, axis=2) + eps2
        inv = 1.0 / np.sqrt(np.maximum(d2, tiny))
        rows = np.arange(s, e)
        inv[rows - s, rows] = 0.0          # no self-interaction
        total += float(mass[s:e] @ inv @ mass)
    return -0.5 * G * total * scale, method


def group_energies(pos, vel, mass, u=None, softening=0.0, max_direct=4000):
    """Dictionary: e_kin (about the centre of mass), e_therm (sum m u), e_grav, virial, bound, grav_method."""
    M = mass.sum()
    vcm = (mass[:, None] * vel).sum(axis=0) / M
    ek = 0.5 * float(np.sum(mass * np.sum((vel - vcm) ** 2, axis=1)))
    et = float(np.sum(mass * u)) if u is not None else 0.0
    w, method = gravitational_energy(pos, mass, softening, max_direct=max_direct)
    virial = (ek + et) / abs(w) if w != 0 else float("inf")
    return {"e_kin": ek, "e_therm": et, "e_grav": w, "virial": virial, "bound": int(ek + et < abs(w)),
            "grav_method": method}


# ---------------------------------------------------------------------------------------------
# The finder

def find_fragments(snap, threshold=None, threshold_factor=100.0, b=1.0, linking_length=None, min_members=20,
                   bound_only=False, softening=0.0, max_direct=4000, engine="auto"):
    """Fragments of a snapshot (a cf_snapshot.Snapshot or a path). Returns (catalogue, info): catalogue
    is a list of dictionaries with CATALOGUE_COLUMNS (and "particles": the member indices into the
    snapshot's arrays), largest first; info has the threshold, the
    number of candidates and the number of groups before the --bound cut."""
    if isinstance(snap, str):
        snap = cf_snapshot.load(snap)
    for need in ("Coordinates", "Velocities", "Masses", "Density"):
        if need not in snap:
            raise FragmentError(f"snapshot '{snap.path}': no {need} dataset")
    rho_thr = float(threshold) if threshold is not None else float(threshold_factor) * RHO0
    rho = np.asarray(snap["Density"], float)
    cand = np.nonzero(rho > rho_thr)[0]
    pos = np.asarray(snap["Coordinates"], float)[cand]
    vel = np.asarray(snap["Velocities"], float)[cand]
    m = np.asarray(snap["Masses"], float)[cand]
    u = np.asarray(snap["InternalEnergy"], float)[cand] if "InternalEnergy" in snap else None
    if linking_length is not None:
        lr = np.full(len(cand), float(linking_length))
    else:
        if "SmoothingLength" not in snap:
            raise FragmentError(f"snapshot '{snap.path}': no SmoothingLength dataset (use --linking-length)")
        lr = b * np.asarray(snap["SmoothingLength"], float)[cand]
        if len(lr) and not np.all(lr > 0):
            raise FragmentError(f"snapshot '{snap.path}': SmoothingLength is not positive for every dense "
                                f"particle (use --linking-length)")
    info = {"threshold": rho_thr, "candidates": int(len(cand)), "groups_all": 0}
    if len(cand) == 0:
        return [], info
    lab = friends_of_friends(pos, lr, engine)
    sizes = np.bincount(lab)
    big = np.nonzero(sizes >= min_members)[0]
    info["groups_all"] = int(len(big))
    dens_unit = float(snap.units.get("density_g_cm3", np.nan))
    mass_msun = float(snap.units.get("mass_g", np.nan)) / MSUN_G
    order = np.argsort(lab, kind="stable")
    starts = np.concatenate([[0], np.cumsum(sizes)])
    cat = []
    for g in big:
        idx = order[starts[g]:starts[g + 1]]
        mg, pg, vg, rg = m[idx], pos[idx], vel[idx], rho[cand][idx]
        M = float(mg.sum())
        c = (mg[:, None] * pg).sum(axis=0) / M
        vc = (mg[:, None] * vg).sum(axis=0) / M
        d = np.sqrt(np.sum((pg - c) ** 2, axis=1))
        en = group_energies(pg, vg, mg, None if u is None else u[idx], softening, max_direct)
        if bound_only and not en["bound"]:
            continue
        mean_rho = float(np.sum(mg * rg) / M)
        cat.append({"members": int(len(idx)), "mass": M, "mass_msun": M * mass_msun,
                    "x": c[0], "y": c[1], "z": c[2], "vx": vc[0], "vy": vc[1], "vz": vc[2],
                    "radius": float(np.sqrt(np.sum(mg * d**2) / M)), "radius_max": float(d.max()),
                    "mean_density": mean_rho, "mean_density_g_cm3": mean_rho * dens_unit,
                    "max_density": float(rg.max()), "particles": cand[idx], **en})
    cat.sort(key=lambda r: -r["mass"])
    for k, r in enumerate(cat):
        r["id"] = k
    return cat, info


def write_catalogue(path, cat):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(CATALOGUE_COLUMNS)
        for r in cat:
            w.writerow([r[c] if isinstance(r[c], (str, int, np.integer)) else f"{r[c]:.8g}" for c in CATALOGUE_COLUMNS])


def read_catalogue(path):
    """The catalogue CSV as a list of dictionaries (numbers as float, except grav_method)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: (v if k == "grav_method" else float(v)) for k, v in r.items()} for r in rows]


def snapshot_number(path):
    m = re.search(r"(\d+)(?=\.h5$|\.hdf5$)", os.path.basename(path))
    return m.group(1) if m else os.path.splitext(os.path.basename(path))[0]


def plot_map(snap, cat_labels, out, cat):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pos = snap["Coordinates"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.5))
    r = np.sqrt(np.sum(pos**2, axis=1))
    ext = max(float(np.percentile(r, 99.5)) * 1.1, 1e-6) if len(r) else 1.0
    for ax, (a, b, la, lb) in zip(axes, [(0, 1, "x", "y"), (0, 2, "x", "z")]):
        ax.scatter(pos[:, a], pos[:, b], s=0.3, c="0.75", linewidths=0)
        for row, sel in zip(cat, cat_labels):
            ax.scatter(pos[sel, a], pos[sel, b], s=1.5, linewidths=0)
            ax.annotate(str(int(row["id"])), (row["xyz"[a]], row["xyz"[b]]), fontsize=7)
        ax.set_xlim(-ext, ext)
        ax.set_ylim(-ext, ext)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{la} [R]")
        ax.set_ylabel(f"{lb} [R]")
    fig.suptitle(f"{os.path.basename(snap.path)}: t = {snap.time:.4g} τ, {len(cat)} fragments")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def plot_summary(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = np.array([r["time"] for r in rows])
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
    a1.plot(t, [r["count"] for r in rows], "o-", label="fragments")
    a1.plot(t, [r["count_bound"] for r in rows], "s--", label="bound")
    a1.set_ylabel("number")
    a1.legend(fontsize=9)
    a1.grid(True, alpha=0.25)
    lm = np.array([r["largest_mass_msun"] for r in rows], float)
    tm = np.array([r["mass_in_fragments_msun"] for r in rows], float)
    if np.any(lm > 0):
        a2.semilogy(t[lm > 0], lm[lm > 0], "o-", label="largest")
        a2.semilogy(t[tm > 0], tm[tm > 0], "s--", label="all fragments")
        a2.legend(fontsize=9)
    a2.set_ylabel("mass [Msun]")
    a2.set_xlabel("t [τ]")
    a2.grid(True, which="both", alpha=0.25)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("snapshots", nargs="+", help="snapshot_NNNN.h5 files")
    p.add_argument("--outdir", help="folder for the catalogues and the summary (default: the first snapshot's folder)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--threshold", type=float, help="density threshold, code units (M/R^3)")
    g.add_argument("--threshold-factor", type=float, default=100.0,
                   help="density threshold as a multiple of 3/(4 pi) (default 100)")
    lk = p.add_mutually_exclusive_group()
    lk.add_argument("--b", type=float, default=1.0, help="linking length in units of SmoothingLength (default 1)")
    lk.add_argument("--linking-length", type=float, help="fixed linking length, code units")
    p.add_argument("--min-members", type=int, default=20, help="smallest group kept (default 20)")
    p.add_argument("--bound", action="store_true", help="keep only groups with E_kin + E_therm < |W|")
    p.add_argument("--softening", type=float, default=0.0, help="Plummer softening in W, code units (default 0)")
    p.add_argument("--max-direct", type=int, default=4000,
                   help="direct pair sum up to this many members, subsample above (default 4000)")
    p.add_argument("--maps", action="store_true", help="also draw fragments_NNNN.png for each snapshot")
    p.add_argument("--engine", choices=["auto", "scipy", "numpy"], default="auto",
                   help="neighbour search: cKDTree (scipy) or a numpy cell grid (default: scipy if present)")
    a = p.parse_args(argv)
    if a.min_members < 1:
        p.error("--min-members must be at least 1")
    outdir = a.outdir or os.path.dirname(os.path.abspath(a.snapshots[0]))
    rows = []
    status = 0
    for s in a.snapshots:
        try:
            snap = cf_snapshot.load(s)
            cat, info = find_fragments(snap, a.threshold, a.threshold_factor, a.b, a.linking_length,
                                       a.min_members, a.bound, a.softening, a.max_direct, a.engine)
        except (cf_snapshot.SnapshotError, FragmentError, OSError, KeyError) as e:
            print(f"cf_fragments: error: {s}: {e}" if s not in str(e) else f"cf_fragments: error: {e}",
                  file=sys.stderr)
            status = 1
            continue
        num = snapshot_number(s)
        out = os.path.join(outdir, f"fragments_{num}.csv")
        write_catalogue(out, cat)
        msun = float(snap.units.get("mass_g", np.nan)) / MSUN_G
        nb = sum(r["bound"] for r in cat)
        largest = cat[0]["mass"] if cat else 0.0
        rows.append({"snapshot": os.path.basename(s), "time": snap.time,
                     "time_myr": snap.time_s / (1e6 * cf_snapshot.YEAR_S) if "time_s" in snap.units else np.nan,
                     "count": len(cat), "count_bound": nb, "largest_mass": largest,
                     "largest_mass_msun": largest * msun,
                     "mass_in_fragments": sum(r["mass"] for r in cat),
                     "mass_in_fragments_msun": sum(r["mass"] for r in cat) * msun})
        print(f"{s}: t = {snap.time:.4g}; threshold {info['threshold']:.4g} (code), {info['candidates']} dense "
              f"particles, {len(cat)} fragments ({nb} bound) with >= {a.min_members} members; "
              f"largest {largest:.4g} = {largest * msun:.4g} Msun -> {out}")
        if a.maps:
            sel = [r["particles"] for r in cat]
            plot_map(snap, sel, os.path.join(outdir, f"fragments_{num}.png"), cat)
    if rows:
        rows.sort(key=lambda r: r["time"])
        summ = os.path.join(outdir, "fragments_summary.csv")
        keys = list(rows[0].keys())
        with open(summ, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(keys)
            for r in rows:
                w.writerow([r[k] if isinstance(r[k], (str, int)) else f"{r[k]:.8g}" for k in keys])
        plot_summary(rows, os.path.join(outdir, "fragments_summary.png"))
        print(f"{'time':>10} {'count':>6} {'bound':>6} {'largest [Msun]':>15}  snapshot")
        for r in rows:
            print(f"{r['time']:>10.4g} {r['count']:>6d} {r['count_bound']:>6d} {r['largest_mass_msun']:>15.4g}  "
                  f"{r['snapshot']}")
        print(summ)
    return status


if __name__ == "__main__":
    sys.exit(main())
