"""The slurm executor on a real single-node Slurm cluster: a 12-point sweep runs as one job array (one task
per point) and gives the same sweep.csv as the local executor (the runs are lockstep: identical metrics).

    test_sweep_slurm.py BUILD/bin/ntv

The cluster (munged, slurmctld, slurmd, all in a temporary folder) is started here and stopped at the end.
Exit 77 (CTest: skipped) with the reason when Slurm cannot run on this machine.
"""

import csv
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from slurm_cluster import ClusterUnavailable, SlurmCluster  # noqa: E402

SKIP = 77


def sweep(ntv, out, executor, env, *more, file="gains.yaml"):
    r = subprocess.run([ntv, "sweep", os.path.join(HERE, file), "--output", out, "--executor", executor,
                        "--no-plot", *more], env=env, capture_output=True, text=True, timeout=240)
    if r.returncode != 0:
        sys.exit(f"ntv sweep --executor {executor} failed ({r.returncode}):\n{r.stderr}")
    return r.stderr


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ntv = os.path.abspath(sys.argv[1])
    work = tempfile.mkdtemp(prefix="sweep_slurm_", dir=os.path.abspath("test_scratch") if os.path.isdir("test_scratch") else None)
    try:
        cluster = SlurmCluster(cpus=2)
        cluster.__enter__()
    except ClusterUnavailable as e:
        print(f"SKIPPED: Slurm cannot run here: {e}")
        return SKIP
    try:
        log = sweep(ntv, os.path.join(work, "slurm"), "slurm", cluster.env)
        print(log)
        assert "submitting 12 as a Slurm array" in log, log
        tasks = sorted(glob.glob(os.path.join(work, "slurm", "slurm", "task-*.out")))
        assert len(tasks) == 12, f"expected one Slurm task output per point, got {tasks}"
        with open(os.path.join(work, "slurm", "sweep.csv")) as f:
            first_csv = f.read()

        # Resume on Slurm, submitted without waiting: three points lose their results, the rerun submits only
        # those three, and --gather after the job has ended gives the same sweep.csv.
        for point in ("0002", "0005", "0011"):
            shutil.rmtree(os.path.join(work, "slurm", "points", point))
        log = sweep(ntv, os.path.join(work, "slurm"), "slurm", cluster.env, "--no-wait")
        print(log)
        assert "9 done already; submitting 3 as a Slurm array" in log, log
        job = re.search(r"Slurm job (\d+) submitted", log).group(1)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            q = subprocess.run(["squeue", "-h", "-j", job], env=cluster.env, capture_output=True, text=True)
            if q.returncode == 0 and not q.stdout.strip():
                break
            time.sleep(1)
        else:
            sys.exit(f"Slurm job {job} did not end within 120 s")
        sweep(ntv, os.path.join(work, "slurm"), "slurm", cluster.env, "--gather")
        with open(os.path.join(work, "slurm", "sweep.csv")) as f:
            resumed_csv = f.read()
        if resumed_csv != first_csv:
            sys.exit(f"sweep.csv after the resume differs:\n{resumed_csv}\n--- before\n{first_csv}")

        # Failing points (a node killed, a refused value, a diverging law) are rows on Slurm as locally.
        sweep(ntv, os.path.join(work, "failing_slurm"), "slurm", cluster.env, file="failing.yaml")
    finally:
        cluster.stop()
    sweep(ntv, os.path.join(work, "local"), "local", dict(os.environ))
    with open(os.path.join(work, "slurm", "sweep.csv")) as f:
        slurm_csv = f.read()
    with open(os.path.join(work, "local", "sweep.csv")) as f:
        local_csv = f.read()
    table = rows(os.path.join(work, "slurm", "sweep.csv"))
    assert len(table) == 12, slurm_csv
    bad = [r for r in table if r["status"] != "ok" or not r["e_max"]]
    assert not bad, f"points without a result: {bad}"
    if slurm_csv != local_csv:
        sys.exit(f"sweep.csv differs between the executors:\n--- slurm\n{slurm_csv}\n--- local\n{local_csv}")
    print(f"the slurm and local sweep.csv are identical (12 points):\n{slurm_csv}")
    sweep(ntv, os.path.join(work, "failing_local"), "local", dict(os.environ), file="failing.yaml")
    with open(os.path.join(work, "failing_slurm", "sweep.csv")) as f:
        failing_slurm = f.read()
    with open(os.path.join(work, "failing_local", "sweep.csv")) as f:
        failing_local = f.read()
    statuses = [r["status"] for r in rows(os.path.join(work, "failing_slurm", "sweep.csv"))]
    assert "failed" in statuses and "refused" in statuses, failing_slurm
    if failing_slurm != failing_local:
        sys.exit(f"failing sweep.csv differs:\n--- slurm\n{failing_slurm}\n--- local\n{failing_local}")
    print(f"failing points, the same rows on both executors:\n{failing_slurm}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
