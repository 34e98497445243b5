#!/usr/bin/python3
"""Checks the layout of a cloudfall snapshot with h5py, independently of the C++ reader.

    check_snapshot_h5py.py --test-core BUILD/bin/test_core
        runs test_core's hidden test "[snapshot-fixture]" to write a small snapshot with known
        values into a temporary directory, checks its layout and values with h5py, reads it with
        share/scripts/cf_snapshot.py, and checks that the C++ reader names a dataset deleted with
        h5py (hidden test "[snapshot-read-error]"); with yt or pynbody installed, also opens it
        with them.
    check_snapshot_h5py.py snapshot_0000.h5 [...]
        checks the layout of existing snapshots only.

Exits non-zero on the first failed check.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.normpath(os.path.join(HERE, "..", "..", "..", "share", "scripts"))
sys.path.insert(0, SCRIPTS)
import cf_snapshot  # noqa: E402

M_SUN = 1.989e33
PARSEC = 3.0857e18
G = 6.674e-8

SCALARS = ["Masses", "SmoothingLength", "Density", "InternalEnergy", "Pressure", "Temperature", "Potential",
           "SoundSpeed", "InternalEnergyRate"]
VECTORS = ["Coordinates", "Velocities", "Acceleration"]
CODE_UNITS = {  # unit word -> /Units attribute with its cgs value
    "code_length": "length_cm", "code_mass": "mass_g", "code_time": "time_s", "code_velocity": "velocity_cm_s",
    "code_density": "density_g_cm3", "code_specific_energy": "specific_energy_erg_g", "code_energy": "energy_erg",
    "code_pressure": "pressure_dyn_cm2", "code_acceleration": "acceleration_cm_s2",
}


def check(condition, message):
    if not condition:
        raise AssertionError(message)


def text(value):
    return value.decode("utf-8") if isinstance(value, bytes) else str(value)


def expect_attr(obj, name, dtype_kind, size, where):
    check(name in obj.attrs, f"{where}: missing attribute {name}")
    value = np.asarray(obj.attrs[name])
    check(value.size == size, f"{where}/{name}: {value.size} values, expected {size}")
    if dtype_kind:
        check(value.dtype.kind == dtype_kind, f"{where}/{name}: dtype {value.dtype}, expected kind {dtype_kind}")
    return value


def check_layout(path):
    """The GADGET-style layout every cloudfall snapshot has. Returns N."""
    with h5py.File(path, "r") as f:
        for group in ("Header", "PartType0", "Units", "Config"):
            check(group in f and isinstance(f[group], h5py.Group), f"{path}: no group /{group}")
        h = f["Header"]
        this_file = expect_attr(h, "NumPart_ThisFile", "i", 6, "/Header")
        check(this_file.dtype.itemsize == 4, "/Header/NumPart_ThisFile: not int32")
        total = expect_attr(h, "NumPart_Total", "u", 6, "/Header")
        high = expect_attr(h, "NumPart_Total_HighWord", "u", 6, "/Header")
        n = int(total[0]) + (int(high[0]) << 32)
        check(int(this_file[0]) == n, "/Header: NumPart_ThisFile[0] != NumPart_Total[0]")
        check(not this_file[1:].any() and not total[1:].any(), "/Header: particles of types other than gas")
        check(not expect_attr(h, "MassTable", "f", 6, "/Header").any(), "/Header/MassTable: not all 0")
        check(int(expect_attr(h, "NumFilesPerSnapshot", "i", 1, "/Header")) == 1, "NumFilesPerSnapshot != 1")
        check(float(expect_attr(h, "BoxSize", "f", 1, "/Header")) > 0, "/Header/BoxSize <= 0")
        for name, value in (("Redshift", 0.0), ("Omega0", 0.0), ("OmegaLambda", 0.0), ("HubbleParam", 1.0)):
            check(float(expect_attr(h, name, "f", 1, "/Header")) == value, f"/Header/{name} != {value}")
        for flag in ("Flag_Sfr", "Flag_Cooling", "Flag_StellarAge", "Flag_Metals", "Flag_Feedback"):
            check(int(expect_attr(h, flag, "i", 1, "/Header")) == 0, f"/Header/{flag} != 0")
        check(int(expect_attr(h, "Flag_DoublePrecision", "i", 1, "/Header")) == 1, "Flag_DoublePrecision != 1")
        expect_attr(h, "Time", "f", 1, "/Header")
        expect_attr(h, "Step", "i", 1, "/Header")
        check(isinstance(h.attrs["CodeVersion"], (str, bytes)), "/Header/CodeVersion: not a string")
        check("Code" not in h.attrs, "/Header/Code would make yt test for SWIFT")
        expect_attr(h, "Periodic", "i", 3, "/Header")
        expect_attr(h, "DomainLeftEdge", "f", 3, "/Header")
        expect_attr(h, "DomainRightEdge", "f", 3, "/Header")

        units = {k: float(np.asarray(v).item()) for k, v in f["Units"].attrs.items()}
        for name in list(CODE_UNITS.values()) + ["UnitLength_in_cm", "UnitMass_in_g", "UnitVelocity_in_cm_per_s",
                                                  "UnitTime_in_s", "UnitEnergy_in_cgs"]:
            check(name in units and units[name] > 0, f"/Units/{name}: missing or not positive")
        check(units["UnitLength_in_cm"] == units["length_cm"], "/Units: UnitLength_in_cm != length_cm")
        check(units["UnitMass_in_g"] == units["mass_g"], "/Units: UnitMass_in_g != mass_g")
        check(units["UnitVelocity_in_cm_per_s"] == units["velocity_cm_s"], "/Units: velocity names disagree")
        check(np.isclose(units["velocity_cm_s"] ** 2, G * units["mass_g"] / units["length_cm"], rtol=1e-12),
              "/Units: velocity^2 != G M / R")
        check(isinstance(f["Config"].attrs.get("yaml"), (str, bytes)), "/Config/yaml: missing or not a string")

        gas = f["PartType0"]
        ids = gas["ParticleIDs"]
        check(ids.dtype == np.dtype("<i8") and ids.shape == (n,), f"ParticleIDs: {ids.dtype} {ids.shape}")
        for name in SCALARS + VECTORS:
            check(name in gas, f"/PartType0/{name}: missing")
        for name, dset in gas.items():
            where = f"/PartType0/{name}"
            check(dset.shape in ((n,), (n, 3)), f"{where}: shape {dset.shape}, expected ({n},) or ({n}, 3)")
            if name in VECTORS:
                check(dset.shape == (n, 3), f"{where}: shape {dset.shape}")
            if name != "ParticleIDs":
                check(dset.dtype == np.dtype("<f8"), f"{where}: dtype {dset.dtype}, expected float64")
            unit = text(dset.attrs.get("units", b"?"))
            factor = float(np.asarray(dset.attrs.get("cgs_conversion_factor", np.nan)).item())
            check(text(dset.attrs.get("description", "")) != "", f"{where}: no description")
            check(np.isfinite(factor) and factor > 0, f"{where}: cgs_conversion_factor {factor}")
            if unit in CODE_UNITS:
                check(factor == units[CODE_UNITS[unit]], f"{where}: factor {factor} != /Units for {unit}")
            elif unit in ("1", "K"):
                check(factor == 1.0, f"{where}: factor {factor} for unit {unit}")
        check(text(gas["Temperature"].attrs["units"]) == "K", "Temperature not in K")
    print(f"ok: {path}: layout ({n} particles)")
    return n


def fixture_values(n=5):
    """What tests/unit/test_snapshot.cpp's hidden fixture writes (same float64 arithmetic)."""
    i = np.arange(n, dtype=np.float64)
    return {
        "ParticleIDs": 100 + np.arange(n, dtype=np.int64),
        "Coordinates": np.stack([0.1 * i, -0.2 * i, 0.3 * i], axis=1),
        "Velocities": np.stack([0.01 * i, 0.02 * i, 0.03 * i], axis=1),
        "Acceleration": np.stack([-i, 2.0 * i, -3.0 * i], axis=1),
        "Masses": np.full(n, 0.2),
        "SmoothingLength": 0.05 * (i + 1.0),
        "Density": 1.0 + i,
        "InternalEnergy": 2.0 + i,
        "InternalEnergyRate": -0.1 * i,
        "Pressure": 3.0 + i,
        "SoundSpeed": 0.5 + i,
        "Temperature": 10.0 * (i + 1.0),
        "Potential": -1.0 - i,
        "H2Fraction": 0.1 * i,
        "DustVelocity": np.stack([i, -i, 0.5 * i], axis=1),
    }


def check_fixture(path):
    with h5py.File(path, "r") as f:
        h = f["Header"].attrs
        check(float(h["Time"]) == 0.25 and int(h["Step"]) == 42, "fixture: Time/Step")
        check(text(h["CodeVersion"]) == "fixture", "fixture: CodeVersion")
        check(text(f["Config"].attrs["yaml"]) == "run:\n  end_time: 1.0\n", "fixture: /Config/yaml")
        check(float(f["Units"].attrs["UnitMass_in_g"]) == M_SUN, "fixture: UnitMass_in_g")
        check(float(f["Units"].attrs["UnitLength_in_cm"]) == PARSEC, "fixture: UnitLength_in_cm")
        gas = f["PartType0"]
        expected = fixture_values()
        check(sorted(gas.keys()) == sorted(expected.keys()), f"fixture: datasets {sorted(gas.keys())}")
        for name, values in expected.items():
            check(np.array_equal(gas[name][()], values), f"fixture: /PartType0/{name} = {gas[name][()]}")
        check(text(gas["DustVelocity"].attrs["units"]) == "code_velocity", "fixture: DustVelocity units")
        check(text(gas["H2Fraction"].attrs["description"]) == "molecular hydrogen fraction",
              "fixture: H2Fraction description")
        box = float(h["BoxSize"])
        check(box / 2 >= np.abs(expected["Coordinates"]).max(), "fixture: BoxSize does not enclose the particles")
    print(f"ok: {path}: values")


def check_reader_module(path):
    snap = cf_snapshot.load(path)
    check(snap.n == 5 and snap.step == 42 and snap.time == 0.25, "cf_snapshot: n/step/time")
    check(np.array_equal(snap.cgs("Coordinates"), fixture_values()["Coordinates"] * PARSEC), "cf_snapshot: cgs")
    check(np.array_equal(snap.cgs("Masses"), np.full(5, 0.2 * M_SUN)), "cf_snapshot: mass in g")
    check(snap.field_units["InternalEnergyRate"] == "code_specific_energy/code_time", "cf_snapshot: units")
    kwargs = cf_snapshot.yt_load_kwargs(path)
    check(kwargs["unit_base"]["UnitLength_in_cm"] == PARSEC, "cf_snapshot: yt unit_base")
    check(all(lo < -0.8 and hi > 1.2 for lo, hi in kwargs["bounding_box"]), "cf_snapshot: bounding box")
    script = os.path.join(SCRIPTS, "cf_snapshot.py")
    run = subprocess.run([sys.executable, script, path, "--config"], capture_output=True, text=True)
    check(run.returncode == 0, f"cf_snapshot.py failed: {run.stderr}")
    for word in ("N = 5 gas particles", "DustVelocity", "code_velocity", "end_time: 1.0"):
        check(word in run.stdout, f"cf_snapshot.py summary lacks {word!r}:\n{run.stdout}")
    with tempfile.NamedTemporaryFile("w", suffix=".h5", delete=False) as t:
        t.write("not HDF5\n")
    try:
        run = subprocess.run([sys.executable, script, t.name], capture_output=True, text=True)
        check(run.returncode == 1 and "not an HDF5 file" in run.stderr, f"cf_snapshot.py on text: {run.stderr}")
    finally:
        os.unlink(t.name)
    print("ok: share/scripts/cf_snapshot.py reads it and prints the summary")


def check_cxx_names_missing_dataset(test_core, path, tmp):
    damaged = os.path.join(tmp, "damaged.h5")
    shutil.copyfile(path, damaged)
    with h5py.File(damaged, "r+") as f:
        del f["PartType0/Density"]
    env = dict(os.environ, CLOUDFALL_SNAPSHOT_FIXTURE=damaged,
               CLOUDFALL_SNAPSHOT_EXPECT_ERROR=f"snapshot '{damaged}': missing dataset '/PartType0/Density'")
    run = subprocess.run([test_core, "[snapshot-read-error]"], env=env, capture_output=True, text=True)
    check(run.returncode == 0 and "All tests passed" in run.stdout,
          f"C++ reader on a snapshot without Density:\n{run.stdout}{run.stderr}")
    print("ok: the C++ reader names the missing dataset")


def check_with_yt(path):
    try:
        import yt  # noqa: F401
    except ImportError:
        print("skip: yt is not installed (Debian 12: apt install python3-yt)")
        return
    yt.set_log_level(40)
    ds = yt.load(path, **cf_snapshot.yt_load_kwargs(path))
    ad = ds.all_data()
    masses = ad["PartType0", "Masses"].to("g").value
    check(np.allclose(masses, 0.2 * M_SUN, rtol=1e-12), f"yt: masses {masses}")
    x = ad["PartType0", "Coordinates"].to("cm").value
    check(np.allclose(np.sort(x[:, 0]), np.sort(fixture_values()["Coordinates"][:, 0]) * PARSEC), "yt: positions")
    print(f"ok: yt {yt.__version__} opens it as {type(ds).__name__}")


def check_with_pynbody(path):
    try:
        import pynbody
    except ImportError:
        print("skip: pynbody is not installed")
        return
    s = pynbody.load(path)
    check(len(s.gas) == 5, f"pynbody: {len(s.gas)} gas particles")
    print(f"ok: pynbody opens it as {type(s).__name__}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--test-core", help="the test_core executable (writes the fixture)")
    parser.add_argument("snapshots", nargs="*", help="existing snapshots to check")
    args = parser.parse_args()
    if not args.test_core and not args.snapshots:
        parser.error("give --test-core or snapshot files")
    for path in args.snapshots:
        check_layout(path)
    if args.test_core:
        with tempfile.TemporaryDirectory(prefix="cf-snapshot-check-") as tmp:
            path = os.path.join(tmp, "snapshot_0000.h5")
            env = dict(os.environ, CLOUDFALL_SNAPSHOT_FIXTURE=path)
            run = subprocess.run([args.test_core, "[snapshot-fixture]"], env=env, capture_output=True, text=True)
            check(run.returncode == 0 and os.path.exists(path),
                  f"{args.test_core} [snapshot-fixture] wrote nothing:\n{run.stdout}{run.stderr}")
            check(sorted(os.listdir(tmp)) == ["snapshot_0000.h5"], f"left behind: {os.listdir(tmp)}")
            check_layout(path)
            check_fixture(path)
            check_reader_module(path)
            check_cxx_names_missing_dataset(args.test_core, path, tmp)
            check_with_yt(path)
            check_with_pynbody(path)
    print("all snapshot checks passed")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except AssertionError as e:
        print(f"FAILED: {e}", file=sys.stderr)
        sys.exit(1)
