#!/usr/bin/python3
"""Side by side: one scenario run by `ntv launch` of several builds, interleaved A B B A ...

Each build runs with its own launcher, so builds whose node files or flags differ (which bench_loop
--full-lockstep cannot start with today's launcher) still compare. Per run: the loop's rate, the plant's
steps over its wall time from step 0 to the end (plant_summary.json), and whether the run succeeded. Per
build: the median rate and whether every run wrote the same plant.csv; per A/B pair the rate ratio of the
last build to the first. Prints JSON.

    bench/launch_ab.py --build before=/tmp/old/build/bin --build after=build/bin \
        --scenario scenarios/soak.yaml --set duration=20 --reps 5
"""
import argparse
import hashlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile


def run_once(ntv, scenario, sets, run_dir, domain):
    if os.path.exists(run_dir):
        shutil.rmtree(run_dir)
    cmd = [ntv, "launch", scenario, "--run-dir", run_dir, "--no-plot", "--quiet"]
    if domain is not None:
        cmd += ["--domain", str(domain)]
    for s in sets:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=3600)
    out = {"exit": proc.returncode}
    try:
        with open(os.path.join(run_dir, "plant_summary.json")) as f:
            plant = json.load(f)
        with open(os.path.join(run_dir, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(run_dir, "plant.csv"), "rb") as f:
            out["plant_csv_sha256"] = hashlib.sha256(f.read()).hexdigest()
    except (OSError, ValueError) as e:
        out["error"] = str(e)
        out["output_tail"] = proc.stdout[-2000:]
        return out
    out["steps"] = plant["steps"]
    out["wall_time_s"] = plant["wall_time_s"]
    out["steps_per_s"] = round(plant["steps"] / plant["wall_time_s"], 1) if plant["wall_time_s"] > 0 else None
    out["missed_periods"] = plant.get("missed_periods")
    out["success"] = bool(summary.get("success"))
    if not out["success"]:
        out["failure"] = summary.get("failure")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", required=True, help="LABEL=BIN_DIR (holding ntv)")
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--set", action="append", default=[], help="passed to ntv launch --set")
    ap.add_argument("--build-set", action="append", default=[],
                    help="LABEL=KEY=VALUE: a --set for that build only (a setting older builds do not know)")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--domain", type=int, default=None, help="DDS domain of every run (default: the launcher's choice)")
    ap.add_argument("--dir", default=None, help="run folders (default: a temporary folder)")
    a = ap.parse_args()
    builds = []
    for b in a.build:
        label, sep, path = b.partition("=")
        if not sep or not label or not os.access(os.path.join(path, "ntv"), os.X_OK):
            sys.exit(f"--build wants LABEL=BIN_DIR with an ntv in it: {b}")
        builds.append((label, os.path.join(os.path.abspath(path), "ntv")))
    own_sets = {label: [] for label, _ in builds}
    for b in a.build_set:
        label, sep, kv = b.partition("=")
        if not sep or label not in own_sets or "=" not in kv:
            sys.exit(f"--build-set wants LABEL=KEY=VALUE of a --build: {b}")
        own_sets[label].append(kv)
    base = a.dir or tempfile.mkdtemp(prefix="launch_ab_")
    scenario = os.path.abspath(a.scenario)
    runs = {label: [] for label, _ in builds}
    for rep in range(a.reps):
        order = builds if rep % 2 == 0 else list(reversed(builds))
        for label, ntv in order:
            r = run_once(ntv, scenario, a.set + own_sets[label], os.path.join(base, f"{label}_{rep}"), a.domain)
            runs[label].append(r)
            print(f"{label} #{rep}: {r.get('steps_per_s')} steps/s, success {r.get('success')}", file=sys.stderr)
    out = {"scenario": a.scenario, "set": a.set, "build_set": own_sets, "reps": a.reps, "dir": base,
           "builds": {}}
    for label, _ in builds:
        rs = runs[label]
        rates = [r["steps_per_s"] for r in rs if r.get("steps_per_s")]
        out["builds"][label] = {
            "steps_per_s_median": statistics.median(rates) if rates else None,
            "all_succeeded": all(r.get("success") for r in rs),
            "plant_csv_identical": len({r.get("plant_csv_sha256") for r in rs}) == 1,
            "runs": rs,
        }
    first, last = builds[0][0], builds[-1][0]
    ratios = []
    for rf, rl in zip(runs[first], runs[last]):
        if rf.get("steps_per_s") and rl.get("steps_per_s"):
            ratios.append(round(rl["steps_per_s"] / rf["steps_per_s"], 3))
    out["rate_ratio_last_to_first"] = {"by_repetition": ratios,
                                       "median": statistics.median(ratios) if ratios else None}
    out["plant_csv_identical_across_builds"] = (
        len({r.get("plant_csv_sha256") for rs in runs.values() for r in rs}) == 1)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
