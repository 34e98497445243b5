"""Runs under mpirun (issue 14, docs/mpi.md): an N-body run on 1, 2 and 3 ranks gives the same particles
bit for bit, the paper's 4k cooling disk (SPH, multigrid, molecular EOS, H2 + CO cooling, the
diagnostics) the same to round-off, and so do the Evrard collapse and two runs with sinks (a
collapse with direct gravity, the Boss-Bodenheimer cloud with the tree), with global and with
individual time steps, with the same IDs, unique, in every snapshot, and with the particles
rebalanced between the ranks; a rank that fails stops every rank with its message; a run with a
module that is not distributed is refused on several ranks with a message and no output; a
checkpoint of 2 ranks resumes on 3 and on 1 bit-identically to the run left alone, and so does a
2-rank run stopped by SIGTERM.

usage: mpi_runs.py CLOUDFALL MPIRUN SOURCE_DIR FIXTURES WORK_DIR
"""
import os
import shutil
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "run"))
import numpy as np  # noqa: E402
import h5py  # noqa: E402
from runtools import run, stats_rows, write  # noqa: E402

cloudfall, mpirun, source, fixtures, work = sys.argv[1:6]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)

env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def mpi(ranks, *args):
    return run(mpirun, "--oversubscribe", "--allow-run-as-root", "-np", str(ranks), "-x", "OMP_NUM_THREADS",
               cloudfall, *args, env=env)


def snapshot_fields(path):
    """{group/dataset: values in ID order} and the IDs of each group."""
    out, ids = {}, {}
    with h5py.File(path, "r") as f:
        for g in f:
            if not g.startswith("PartType"):
                continue
            i = f[g]["ParticleIDs"][:]
            order = np.argsort(i, kind="stable")
            ids[g] = i
            for d in f[g]:
                out[g + "/" + d] = f[g][d][:][order]
        out["NumPart_Total"] = f["Header"].attrs["NumPart_Total"]
    return out, ids


# 1. The same runs on 1 (no mpirun), 2 and 3 ranks: every field of every snapshot bit-identical
# (docs/mpi.md §5). The N-body run checks the gathered direct sum; the paper's 4k cooling disk (25
# steps) the SPH halo with the one-rank cell grid and global-h sample, the replicated multigrid
# solve, and the per-particle EOS and cooling; the adiabatic collapse (62 steps) the tree walk over
# the gathered particles (whose implicit solves turn any round-off difference
# into one of their tolerance within a few steps: without bit-identity T differed by 2% after 25).
CASES = [("tests/freefall_mpi.yaml", [], 0.0),
         ("paper/maclaurin_cooling_4k.yaml", ["--set", "run.end_time=0.45", "--set", "output.snapshot_interval=0.15"],
          0.0),
         ("tests/adiabatic_collapse.yaml", ["--set", "gravity.plugin=tree", "--set", "run.end_time=0.8"], 0.0),
         # Adaptive h and adaptive softening: the tree of the h iteration is built over the rank's
         # extended set, so the neighbour sums run in another order: round-off (measured after 25
         # steps: 2.3e-16 in positions, 6e-16 in rho). 1e-12 allows for its growth over the steps.
         ("tests/evrard.yaml", ["--set", "run.max_steps=25", "--set", "output.snapshot_interval=0.1"], 1e-12),
         # Sinks, replicated on every rank (docs/mpi.md §3): a sink forms at the centre at step 82
         # and takes in 215 particles of every rank by step 137 (direct gravity, adaptive h). The
         # sink sits at the centre of a symmetric cloud, where its coordinates and acceleration are
         # round-off about zero (1e-17, 1e-14): they are measured against the gas's scale below.
         ("tests/sink_collapse.yaml", [], 1e-12)]

# The Boss-Bodenheimer collapse (configs/examples/boss_bodenheimer.yaml) at 2000 particles with
# global steps, run on one rank to t = 1.635, just before its first sink forms; its last snapshot is
# the start of 33 steps on 1, 2 and 3 ranks (adaptive h, tree gravity with adaptive softening), in
# which the sink forms at step 14 from 55 particles and accretes 30 more.
bb = os.path.join(source, "configs", "examples", "boss_bodenheimer.yaml")
prelude = os.path.join(work, "boss_bodenheimer_prelude")
status, text = run(cloudfall, "run", bb, "--output", prelude, "-q", "--set", "run.timesteps=global",
                   "--set", "initial_conditions.particles=2000", "--set", "run.end_time=1.635",
                   "--set", "output.snapshot_interval=1.635", env=dict(env, OMP_NUM_THREADS="2"))
check(status == 0 and os.path.exists(os.path.join(prelude, "snapshot_0001.h5")),
      "Boss-Bodenheimer prelude: runs to t = 1.635 (exit %d)" % status)
with open(bb) as f:
    lines = [l for l in f if not l.startswith("#")]
bb_sinks = write(os.path.join(work, "boss_bodenheimer_sinks.yaml"), "".join(
    "run: {end_time: 0.016, seed: 1979, dt_max: 0.005}\n" if l.startswith("run:") else
    "output: {dir: out, snapshot_interval: 0.004}\n" if l.startswith("output:") else
    "initial_conditions: {plugin: snapshot, file: %s}\n" % os.path.join(prelude, "snapshot_0001.h5")
    if l.startswith("initial_conditions:") else l for l in lines))
CASES.append((bb_sinks, [], 0.0))
# Individual time steps (docs/mpi.md §3): the next sub-step is the earliest end of any rank's
# steps, the halo's particles are predicted by their owners, the limiter's wake-ups go back to the
# owners, and the replicated sinks keep the same bins on every rank: bit for bit again, with global
# h (the disk: multigrid, cooling) and with adaptive h (the Boss-Bodenheimer continuation).
INDIVIDUAL = ["--set", "run.timesteps=individual"]
CASES += [("paper/maclaurin_cooling_4k.yaml", ["--set", "run.end_time=0.3", "--set", "output.snapshot_interval=0.1"]
           + INDIVIDUAL, 0.0, "maclaurin_cooling_4k_individual"),
          ("tests/sink_collapse.yaml", INDIVIDUAL, 1e-12, "sink_collapse_individual"),
          (bb_sinks, INDIVIDUAL, 0.0, "boss_bodenheimer_sinks_individual")]

def compare(name, ranks, one, out, tol):
    """The run in `out` (on `ranks` ranks) against the 1-rank run in `one`: the same snapshots, every
    field within `tol` of the field's scale, unique IDs, the same steps, e_tot and e_rad, sinks.csv."""
    snaps = sorted(f for f in os.listdir(one) if f.startswith("snapshot_") and f.endswith(".h5"))
    check(sorted(f for f in os.listdir(out) if f.startswith("snapshot_") and f.endswith(".h5")) == snaps,
          "%s, %d ranks: the same snapshots" % (name, ranks))
    worst, worst_key = 0.0, ""
    for snap in snaps:
        if not os.path.exists(os.path.join(out, snap)):
            continue
        a, ids_a = snapshot_fields(os.path.join(one, snap))
        b, ids_b = snapshot_fields(os.path.join(out, snap))
        for g, i in ids_b.items():
            check(len(np.unique(i)) == len(i) and np.array_equal(np.sort(i), np.sort(ids_a.get(g, []))),
                  "%s, %d ranks, %s %s: %d IDs, unique, the 1-rank run's" % (name, ranks, snap, g, len(i)))
        check(set(a) == set(b), "%s, %d ranks, %s: the same datasets" % (name, ranks, snap))
        for k in a:
            if k not in b or a[k].shape != b[k].shape or a[k].dtype.kind != "f":
                continue
            # The field's scale: its largest value in any particle type (a sink's coordinates
            # against the gas's).
            field = k.split("/", 1)[-1]
            scale = max([np.max(np.abs(v)) for j, v in a.items()
                         if j.split("/", 1)[-1] == field and v.size and v.dtype.kind == "f"] + [1e-300])
            d = float(np.max(np.abs(a[k] - b[k]))) / scale if a[k].size else 0.0
            if d > worst:
                worst, worst_key = d, snap + " " + k
    check(worst <= tol, "%s, %d ranks: every field of every snapshot within %g of the 1-rank run "
          "(relative to the field's largest value; worst %.3g, %s)" % (name, ranks, tol, worst, worst_key))
    _, ref_rows = stats_rows(os.path.join(one, "stats.csv"))
    _, rows = stats_rows(os.path.join(out, "stats.csv"))
    same_steps = len(rows) == len(ref_rows) and all(r[0] == q[0] for r, q in zip(rows, ref_rows))
    check(same_steps, "%s, %d ranks: stats.csv has the same steps" % (name, ranks))
    if same_steps:
        # e_tot; e_rad, summed over the ranks in another order (round-off).
        for col, what in ((7, "e_tot"), (6, "e_rad")):
            e = max(abs(float(r[col]) - float(q[col])) / max(abs(float(q[col])), 1e-300) for r, q in zip(rows, ref_rows))
            check(e <= max(tol, 1e-12), "%s, %d ranks: %s within %g of the 1-rank run (worst %.2g)"
                  % (name, ranks, what, max(tol, 1e-12), e))
    if os.path.exists(os.path.join(one, "timebins.csv")):  # the bins' occupancy summed over the ranks
        with open(os.path.join(one, "timebins.csv")) as f1, open(os.path.join(out, "timebins.csv")) as fk:
            t1, tk = f1.read(), fk.read()
        check(t1 == tk if tol == 0 else t1.count("\n") == tk.count("\n"),
              "%s, %d ranks: timebins.csv %s the 1-rank run's" % (name, ranks, "is" if tol == 0 else "has the rows of"))
    if os.path.exists(os.path.join(one, "sinks.csv")):  # rank 0's, the sinks being the same on every rank
        with open(os.path.join(one, "sinks.csv")) as f1, open(os.path.join(out, "sinks.csv")) as fk:
            s1, sk = f1.read().splitlines(), fk.read().splitlines()
        ok = len(s1) == len(sk) > 1 and (s1 == sk if tol == 0 else all(
            l1.split(",")[:3] == lk.split(",")[:3] for l1, lk in zip(s1, sk)))
        check(ok, "%s, %d ranks: sinks.csv %s the 1-rank run's (%d lines)"
              % (name, ranks, "is" if tol == 0 else "has the rows of", len(sk)))
    with open(os.path.join(out, "run.log")) as f:
        log = f.read()
    check("decomposition:" in log, "%s, %d ranks: run.log from rank 0 with the decomposition" % (name, ranks))
    return log


config = None
for entry in CASES:
    case, extra, tol = entry[:3]
    config = os.path.join(source, "configs", case)
    name = entry[3] if len(entry) > 3 else os.path.basename(case).replace(".yaml", "")
    one = os.path.join(work, name + "_ranks1")
    status, text = run(cloudfall, "run", config, "--output", one, "-q", *extra, env=env)
    check(status in (0, 4), "%s, 1 rank: runs" % name)
    snaps = sorted(f for f in os.listdir(one) if f.startswith("snapshot_") and f.endswith(".h5"))
    check(len(snaps) >= 2, "%s, 1 rank: %d snapshots" % (name, len(snaps)))
    for ranks in (2, 3):
        out = os.path.join(work, "%s_ranks%d" % (name, ranks))
        status, text = mpi(ranks, "run", config, "--output", out, "-q", *extra)
        check(status in (0, 4), "%s, %d ranks: runs (exit %d)" % (name, ranks, status))
        if status not in (0, 4):
            print(text)
            continue
        compare(name, ranks, one, out, tol)

# Rebalancing (docs/mpi.md §2), forced every 3 steps (any imbalance above 1e-9): the particles move
# between the ranks with their fields and the modules' per-particle records, and the runs stay the
# 1-rank run's, bit for bit with global h and with the sinks' run. With individual steps, forced at
# the start of every cycle, the new cycle's bins travelling with the particles.
FORCED = ["--set", "run.rebalance=1e-9", "--set", "run.rebalance_every=3"]
for case, extra, tol, ranks, name in (("paper/maclaurin_cooling_4k.yaml", CASES[1][1], 0.0, 2, "maclaurin_cooling_4k"),
                                      (bb_sinks, [], 0.0, 3, "boss_bodenheimer_sinks"),
                                      ("tests/evrard.yaml", CASES[3][1], 1e-12, 2, "evrard"),
                                      (bb_sinks, INDIVIDUAL + ["--set", "run.rebalance_every=1"], 0.0, 3,
                                       "boss_bodenheimer_sinks_individual")):
    one = os.path.join(work, name + "_ranks1")
    out = os.path.join(work, "%s_rebalanced_ranks%d" % (name, ranks))
    status, text = mpi(ranks, "run", os.path.join(source, "configs", case), "--output", out, "-q", *FORCED, *extra)
    check(status in (0, 4), "%s, rebalanced on %d ranks: runs (exit %d)" % (name, ranks, status))
    if status not in (0, 4):
        print(text)
        continue
    log = compare(name + " rebalanced", ranks, one, out, tol)
    check(log.count("rebalance at step") >= 2, "%s, rebalanced on %d ranks: %d rebalances in run.log"
          % (name, ranks, log.count("rebalance at step")))

# 2. A rank that fails stops the run on every rank, with its message, on the terminal and in run.log.
throw = write(os.path.join(work, "throw.yaml"),
              "run: {end_time: 0.9, seed: 1}\nunits: {mass: 1.0e4 Msun, length: 12.6 pc}\n"
              "output: {dir: out, snapshot_interval: 0.1}\n"
              "initial_conditions: {plugin: random_sphere, particles: 400, temperature: 10 K}\n"
              "gravity: {plugin: throwing, after_calls: 5, on_rank: 1}\n")
out = os.path.join(work, "throw")
status, text = mpi(2, "run", throw, "--output", out, "--plugin-path", fixtures, "-q")
check(status == 1, "failing rank: exit status 1 (got %d)" % status)
check("rank 1 of 2:" in text and "deliberate failure on rank 1" in text and "'throwing'" in text,
      "failing rank: its message names the rank, the plugin and the failure")
with open(os.path.join(out, "run.log")) as f:
    check("deliberate failure on rank 1" in f.read(), "failing rank: its message is in run.log")
check(not any(".tmp." in f for f in os.listdir(out)), "failing rank: no temporary file left")

# 3. A module that is not distributed (a fixture: every module of the project is): refused before
# anything is written.
out = os.path.join(work, "refused")
status, text = mpi(2, "run", os.path.join(source, "configs", "tests", "freefall_mpi.yaml"), "--output", out, "-q",
                   "--plugin-path", fixtures, "--set", "heating.plugin=nan_injector")
check(status == 1 and "heating 'nan_injector'" in text and "not support distributed runs" in text
      and "docs/mpi.md" in text, "not distributed: refused naming the module (exit %d)" % status)
check(not os.path.exists(out), "not distributed: no output folder")
out = os.path.join(work, "too_few")
status, text = mpi(3, "run", os.path.join(source, "configs", "tests", "freefall_mpi.yaml"), "--output", out, "-q",
                   "--set", "initial_conditions.particles=4")
check(status == 1 and "too few for 3 ranks" in text and not os.path.exists(out),
      "fewer than 2 particles per rank: refused, no output (exit %d)" % status)

# 4. A checkpoint of 2 ranks resumed on 3 ranks, and on 1: the same snapshots, bit for bit, as the
# run left alone (the modules' per-particle records follow their particles, docs/mpi.md §4).
disk = os.path.join(source, "configs", "paper", "maclaurin_cooling_4k.yaml")
disk_sets = ["--set", "run.end_time=0.45", "--set", "output.snapshot_interval=0.15"]
alone = os.path.join(work, "maclaurin_cooling_4k_ranks1")
for resume_ranks in (3, 1):
    out = os.path.join(work, "resume_on_%d" % resume_ranks)
    status, text = mpi(2, "run", disk, "--output", out, "-q", *disk_sets, "--set", "run.max_steps=12")
    check(status == 4 and any(f.startswith("checkpoint_") for f in os.listdir(out)),
          "2 ranks: stopped at run.max_steps with a checkpoint (exit %d)" % status)
    args = ["resume", out, "-q", "--set", "run.max_steps=100000"]
    status, text = mpi(resume_ranks, *args) if resume_ranks > 1 else run(cloudfall, *args, env=env)
    check(status == 0, "2-rank checkpoint resumed on %d rank(s) (exit %d)" % (resume_ranks, status))
    if status != 0:
        print(text)
        continue
    snaps = sorted(f for f in os.listdir(alone) if f.startswith("snapshot_") and f.endswith(".h5"))
    same = sorted(f for f in os.listdir(out) if f.startswith("snapshot_") and f.endswith(".h5")) == snaps
    identical = same
    for snap in snaps if same else []:
        a, _ = snapshot_fields(os.path.join(alone, snap))
        b, _ = snapshot_fields(os.path.join(out, snap))
        identical = identical and set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a)
    check(identical, "2-rank checkpoint resumed on %d rank(s): every snapshot bit-identical to the run left alone"
          % resume_ranks)
    _, rows = stats_rows(os.path.join(out, "stats.csv"))
    _, ref = stats_rows(os.path.join(alone, "stats.csv"))
    check([r[:3] for r in rows] == [q[:3] for q in ref],
          "2-rank checkpoint resumed on %d rank(s): stats.csv has the steps and times of the run left alone"
          % resume_ranks)

# The same with a sink: the Boss-Bodenheimer run stopped on 2 ranks at step 20, six steps after
# its sink formed, and resumed on 3 (the sinks and their records from rank 0's rows of the file).
bb_alone = os.path.join(work, "boss_bodenheimer_sinks_ranks1")
out = os.path.join(work, "resume_sinks_on_3")
status, text = mpi(2, "run", bb_sinks, "--output", out, "-q", "--set", "run.max_steps=20")
check(status == 4, "sinks, 2 ranks: stopped at run.max_steps with a checkpoint (exit %d)" % status)
status, text = mpi(3, "resume", out, "-q", "--set", "run.max_steps=100000")
check(status == 0, "sinks: the 2-rank checkpoint resumed on 3 ranks (exit %d)" % status)
snaps = sorted(f for f in os.listdir(bb_alone) if f.startswith("snapshot_") and f.endswith(".h5"))
identical = status == 0 and sorted(f for f in os.listdir(out) if f.startswith("snapshot_") and f.endswith(".h5")) == snaps
for snap in snaps if identical else []:
    a, _ = snapshot_fields(os.path.join(bb_alone, snap))
    b, _ = snapshot_fields(os.path.join(out, snap))
    identical = identical and set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a)
with open(os.path.join(bb_alone, "sinks.csv")) as f1, open(os.path.join(out, "sinks.csv")) as f2:
    identical = identical and f1.read() == f2.read()
check(identical, "sinks: resumed on 3 ranks, every snapshot and sinks.csv bit-identical to the 1-rank run")

# And with individual time steps: stopped on 2 ranks at step 20 (a full synchronisation, after the
# sink formed), resumed on 3.
bb_alone = os.path.join(work, "boss_bodenheimer_sinks_individual_ranks1")
out = os.path.join(work, "resume_individual_on_3")
status, text = mpi(2, "run", bb_sinks, "--output", out, "-q", "--set", "run.max_steps=20", *INDIVIDUAL)
check(status == 4, "individual steps, 2 ranks: stopped at run.max_steps with a checkpoint (exit %d)" % status)
status, text = mpi(3, "resume", out, "-q", "--set", "run.max_steps=100000")
check(status == 0, "individual steps: the 2-rank checkpoint resumed on 3 ranks (exit %d)" % status)
identical = status == 0
for snap in sorted(f for f in os.listdir(bb_alone) if f.startswith("snapshot_") and f.endswith(".h5")):
    if not identical or not os.path.exists(os.path.join(out, snap)):
        identical = False
        break
    a, _ = snapshot_fields(os.path.join(bb_alone, snap))
    b, _ = snapshot_fields(os.path.join(out, snap))
    identical = set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a)
for table in ("sinks.csv", "timebins.csv"):
    with open(os.path.join(bb_alone, table)) as f1, open(os.path.join(out, table)) as f2:
        identical = identical and f1.read() == f2.read()
check(identical, "individual steps: resumed on 3 ranks, every snapshot, sinks.csv and timebins.csv bit-identical "
      "to the 1-rank run")

# 5. SIGTERM to mpirun reaches every rank: they stop after the same step, write one checkpoint
# together and exit 128 + 15; resumed on 2 ranks the run ends bit-identical to the run left alone.
import signal  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402
out = os.path.join(work, "signal")
proc = subprocess.Popen([mpirun, "--oversubscribe", "--allow-run-as-root", "-np", "2", "-x", "OMP_NUM_THREADS",
                         cloudfall, "run", disk, "--output", out, "-q", *disk_sets],
                        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
t0 = time.time()
while time.time() - t0 < 120 and proc.poll() is None:
    try:
        with open(os.path.join(out, "stats.csv")) as f:
            if sum(1 for _ in f) > 6:
                break
    except FileNotFoundError:
        pass
    time.sleep(0.02)
proc.send_signal(signal.SIGTERM)
text = proc.communicate(timeout=120)[0]
if proc.returncode == 0:
    print("note: the run finished before the signal; the signal check is skipped")
else:
    # (mpirun, signalled itself, exits with its own status, not the ranks' 143.)
    check(proc.returncode != 0 and "SIGTERM received: stopped after step" in text,
          "SIGTERM on 2 ranks: stopped with the checkpoint's message (exit %d)" % proc.returncode)
    check(any(f.startswith("checkpoint_") for f in os.listdir(out)), "SIGTERM on 2 ranks: a checkpoint written")
    status, text = mpi(2, "resume", out, "-q")
    check(status == 0, "SIGTERM on 2 ranks: resumed (exit %d)" % status)
    snaps = sorted(f for f in os.listdir(alone) if f.startswith("snapshot_") and f.endswith(".h5"))
    identical = sorted(f for f in os.listdir(out) if f.startswith("snapshot_") and f.endswith(".h5")) == snaps
    for snap in snaps if identical else []:
        a, _ = snapshot_fields(os.path.join(alone, snap))
        b, _ = snapshot_fields(os.path.join(out, snap))
        identical = identical and set(a) == set(b) and all(np.array_equal(a[k], b[k]) for k in a)
    check(identical, "SIGTERM on 2 ranks, resumed: every snapshot bit-identical to the run left alone")

if failures:
    sys.exit("%d checks failed" % len(failures))
print("all checks passed")
