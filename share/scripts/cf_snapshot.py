#!/usr/bin/python3
"""Read cloudfall snapshots (GADGET-style HDF5) into numpy arrays.

    import cf_snapshot
    snap = cf_snapshot.load("snapshot_0007.h5")
    rho = snap["Density"]            # code units
    rho_cgs = snap.cgs("Density")    # g/cm^3, from the dataset's cgs_conversion_factor
    snap.sinks.n, snap.sinks["Masses"], snap.sinks.cgs("Masses")   # /PartType3 (n = 0 without sinks)
    print(snap.summary())

    # yt's GadgetHDF5 frontend reads no units from the file and puts the domain at [0, BoxSize]:
    ds = yt.load("snapshot_0007.h5", **cf_snapshot.yt_load_kwargs("snapshot_0007.h5"))

Command line: /usr/bin/python3 share/scripts/cf_snapshot.py snapshot_0007.h5 [--config]

Layout (written by core/src/io/snapshot_hdf5.cpp): /Header (GADGET attributes plus Step,
CodeVersion, Periodic, DomainLeftEdge, DomainRightEdge), /PartType0/<field> (N or N x 3, each with
the attributes units, cgs_conversion_factor and description), /PartType3/<field> the sink
particles when there are any (Coordinates, Velocities, Masses, ParticleIDs, Softening, ... and the
sink module's fields, e.g. AccretionRadius, Spin), /Units (cgs value of each code unit), /Config
(attribute yaml: the resolved run configuration).
"""

import argparse
import os
import sys

import h5py
import numpy as np

GAS = "PartType0"
SINKS = "PartType3"
MSUN_G = 1.989e33  # as sdk/include/cloudfall/units.hpp
YEAR_S = 3.15576e7  # Julian year, as sdk/include/cloudfall/units.hpp


class SnapshotError(Exception):
    """A snapshot that cannot be read, with the path in the message."""


def _text(value):
    """An HDF5 string attribute as str (h5py gives str for variable-length, bytes for fixed)."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.shape == ():
        return _text(value[()])
    return str(value)


def _scalar(value):
    value = np.asarray(value)
    return value.item() if value.size == 1 else value


class ParticleFields:
    """The datasets of one /PartTypeN group: numpy arrays in code units, with their units."""

    def __init__(self, group):
        self.group = group     # "PartType0", "PartType3"
        self.fields = {}       # name -> numpy array, code units (N or N x 3)
        self.field_units = {}  # name -> unit string ("code_length", "K", "1", ...)
        self.cgs_factor = {}   # name -> multiply by this to get cgs
        self.description = {}  # name -> one line

    def __getitem__(self, name):
        return self.fields[name]

    def __contains__(self, name):
        return name in self.fields

    @property
    def n(self):
        return len(self.fields["ParticleIDs"]) if "ParticleIDs" in self.fields else 0

    def cgs(self, name):
        """Field `name` in cgs units (K for temperatures, unchanged when dimensionless)."""
        return self.fields[name] * self.cgs_factor[name]

    def read(self, group, path, names=None):
        """Reads the datasets `names` (default: all) of the h5py group `group`."""
        for name in list(group.keys()) if names is None else list(names):
            if name not in group:
                raise SnapshotError(f"snapshot '{path}': missing dataset '/{self.group}/{name}'")
            dset = group[name]
            self.fields[name] = dset[()]
            self.field_units[name] = _text(dset.attrs.get("units", ""))
            self.cgs_factor[name] = float(np.asarray(dset.attrs.get("cgs_conversion_factor", np.nan)).item())
            self.description[name] = _text(dset.attrs.get("description", ""))


class Snapshot(ParticleFields):
    """One snapshot: header, units, configuration text, the gas particle fields (snap["Density"])
    and the sinks' (snap.sinks["Masses"], empty when the snapshot has none)."""

    def __init__(self, path):
        super().__init__(GAS)
        self.path = path
        self.header = {}       # /Header attributes
        self.units = {}        # /Units attributes: cgs value of each code unit
        self.config = ""       # the resolved YAML configuration
        self.sinks = ParticleFields(SINKS)

    @property
    def time(self):
        """Time in code units."""
        return float(self.header["Time"])

    @property
    def time_s(self):
        return self.time * float(self.units["time_s"])

    @property
    def step(self):
        return int(self.header.get("Step", -1))

    @property
    def code_version(self):
        return _text(self.header.get("CodeVersion", ""))

    def positions_cm(self):
        return self.cgs("Coordinates")

    def yt_load_kwargs(self):
        """Keyword arguments for yt.load: unit_base from /Units, bounding_box enclosing the domain."""
        return {"unit_base": yt_unit_base(self.units), "bounding_box": _bounding_box(self.header)}

    def summary(self):
        u = self.units
        lines = []
        lines.append(f"{self.path}: cloudfall {self.code_version or '?'}, step {self.step}, "
                     f"t = {self.time:.6g} (code) = {self.time_s:.6g} s = {self.time_s / YEAR_S / 1e6:.6g} Myr")
        periodic = np.asarray(self.header.get("Periodic", [0, 0, 0])).astype(bool)
        boundary = "periodic " + "".join(a for a, p in zip("xyz", periodic) if p) if periodic.any() else "open"
        lines.append(f"N = {self.n} gas particles; BoxSize = {float(self.header['BoxSize']):.6g} code_length "
                     f"({boundary} boundaries)")
        if self.sinks.n:
            m = float(np.sum(self.sinks["Masses"])) if "Masses" in self.sinks else float("nan")
            lines.append(f"{self.sinks.n} sink particles (/{SINKS}), total mass {m:.6g} code_mass = "
                         f"{m * self.units.get('mass_g', np.nan) / MSUN_G:.6g} Msun; fields: "
                         + ", ".join(self.sinks.fields))
        lines.append("code units: mass {:.6g} g, length {:.6g} cm, time {:.6g} s, velocity {:.6g} cm/s, "
                     "density {:.6g} g/cm^3, specific energy {:.6g} erg/g".format(
                         u["mass_g"], u["length_cm"], u["time_s"], u["velocity_cm_s"], u["density_g_cm3"],
                         u["specific_energy_erg_g"]))
        width = max([len(k) for k in self.fields] + [5])
        uwidth = max([len(v) for v in self.field_units.values()] + [5])
        lines.append(f"{'field':<{width}}  {'shape':<9} {'units':<{uwidth}}  {'min':>12} {'max':>12} "
                     f"{'mean':>12}  {'to cgs':>11}")
        for name, values in self.fields.items():
            shape = "x".join(str(s) for s in values.shape)
            if values.size:
                finite = values[np.isfinite(values)] if values.dtype.kind == "f" else values
                lo, hi, mean = (finite.min(), finite.max(), finite.mean()) if finite.size else (np.nan,) * 3
            else:
                lo = hi = mean = np.nan
            lines.append(f"{name:<{width}}  {shape:<9} {self.field_units.get(name, ''):<{uwidth}}  "
                         f"{lo:>12.5g} {hi:>12.5g} {mean:>12.5g}  {self.cgs_factor.get(name, np.nan):>11.5g}")
        n_lines = len(self.config.splitlines())
        lines.append(f"configuration: {n_lines} lines of YAML in /Config (--config prints it)")
        return "\n".join(lines)


def yt_unit_base(units):
    """yt's unit_base from a /Units dictionary (GadgetHDF5 takes the GADGET names)."""
    return {
        "UnitLength_in_cm": float(units["UnitLength_in_cm"]),
        "UnitMass_in_g": float(units["UnitMass_in_g"]),
        "UnitVelocity_in_cm_per_s": float(units["UnitVelocity_in_cm_per_s"]),
        "UnitEnergy_in_cgs": float(units["UnitEnergy_in_cgs"]),
    }


def _bounding_box(header):
    half = 0.5 * float(header["BoxSize"])
    box = np.array([[-half, half]] * 3)
    periodic = np.asarray(header.get("Periodic", [0, 0, 0])).astype(bool)
    lo = np.asarray(header.get("DomainLeftEdge", [0, 0, 0]), dtype=float)
    hi = np.asarray(header.get("DomainRightEdge", [0, 0, 0]), dtype=float)
    for d in range(3):
        if periodic[d] and hi[d] > lo[d]:
            box[d] = (lo[d], hi[d])
    return box.tolist()


def yt_load_kwargs(path):
    """yt.load(path, **yt_load_kwargs(path)) opens a cloudfall snapshot with the right units and domain."""
    snap = load(path, fields=[])
    return snap.yt_load_kwargs()


def load(path, fields=None):
    """Reads the snapshot at `path`. `fields`: gas datasets to read (default: every dataset in
    /PartType0); the sinks' datasets (/PartType3) are always read whole."""
    if not os.path.exists(path):
        raise SnapshotError(f"cannot open snapshot '{path}': no such file")
    if os.path.isdir(path):
        raise SnapshotError(f"cannot open snapshot '{path}': it is a directory")
    if not h5py.is_hdf5(path):
        raise SnapshotError(f"cannot open snapshot '{path}': not an HDF5 file")
    snap = Snapshot(path)
    with h5py.File(path, "r") as f:
        for group in ("Header", GAS, "Units"):
            if group not in f:
                raise SnapshotError(f"snapshot '{path}': missing group '/{group}' (not a cloudfall snapshot?)")
        snap.header = {k: _scalar(v) if not isinstance(v, (str, bytes)) else _text(v)
                       for k, v in f["Header"].attrs.items()}
        snap.units = {k: float(np.asarray(v).item()) for k, v in f["Units"].attrs.items()}
        if "Config" in f and "yaml" in f["Config"].attrs:
            snap.config = _text(f["Config"].attrs["yaml"])
        snap.read(f[GAS], path, fields)
        if SINKS in f:  # written only when there are sinks (/Header NumPart_Total[3] > 0)
            snap.sinks.read(f[SINKS], path)
    return snap


def main(argv=None):
    parser = argparse.ArgumentParser(description="Summarise cloudfall HDF5 snapshots.")
    parser.add_argument("snapshots", nargs="+", help="snapshot_NNNN.h5 files")
    parser.add_argument("--config", action="store_true", help="also print the resolved YAML configuration")
    parser.add_argument("--yt", action="store_true", help="print the yt.load keyword arguments")
    args = parser.parse_args(argv)
    status = 0
    for i, path in enumerate(args.snapshots):
        try:
            snap = load(path)
        except (SnapshotError, OSError, KeyError) as e:
            print(f"cf_snapshot: error: {e}", file=sys.stderr)
            status = 1
            continue
        if i:
            print()
        print(snap.summary())
        if args.yt:
            print(f"yt.load({path!r}, **{snap.yt_load_kwargs()!r})")
        if args.config:
            print("--- /Config")
            print(snap.config, end="" if snap.config.endswith("\n") else "\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
