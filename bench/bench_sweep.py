#!/usr/bin/python3
"""Local sweep throughput: the same sweep run with N = 1 and N = 2 (or --concurrency ...) points at once, in
one invocation, alternating the N values over --rounds rounds so that load drifts hit every N alike.

    bench/bench_sweep.py build/bin/ntv [--sweep tests/sweep/gains.yaml] [--rounds 2] [--json out.json]

Each measurement is `ntv sweep SWEEP --fresh -j N --no-plot --output TMP`: wall time from start to end of the
command (start-up of every point's node set included), runs per minute = points / wall minutes. Prints JSON.
"""

import argparse
import csv
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))


def machine():
    cpus = os.sched_getaffinity(0)
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            model = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "")
    except OSError:
        pass
    load = os.getloadavg()
    return {"host": platform.node(), "kernel": platform.release(), "cpus": len(cpus), "cpu_model": model,
            "loadavg_at_start": [round(x, 2) for x in load]}


def run_once(ntv, sweep, n, out):
    cmd = [ntv, "sweep", sweep, "--fresh", "-j", str(n), "--no-plot", "--output", out]
    start = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - start
    if r.returncode != 0:
        sys.exit(f"bench_sweep: {' '.join(cmd)} failed ({r.returncode}):\n{r.stderr}")
    with open(os.path.join(out, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    statuses = {}
    for row in rows:
        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
    return {"concurrency": n, "points": len(rows), "wall_s": round(wall, 3),
            "runs_per_minute": round(len(rows) / (wall / 60.0), 2), "statuses": statuses}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("ntv")
    p.add_argument("--sweep", default=os.path.join(HERE, "..", "tests", "sweep", "gains.yaml"))
    p.add_argument("--concurrency", type=int, nargs="+", default=[1, 2])
    p.add_argument("--rounds", type=int, default=2)
    p.add_argument("--json", help="also write the JSON here")
    a = p.parse_args()
    ntv, sweep = os.path.abspath(a.ntv), os.path.abspath(a.sweep)
    report = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
              "machine": machine(), "command": " ".join([sys.argv[0]] + sys.argv[1:]), "sweep": sweep,
              "runs": []}
    with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
        for round_index in range(a.rounds):
            order = a.concurrency if round_index % 2 == 0 else list(reversed(a.concurrency))
            for n in order:
                r = run_once(ntv, sweep, n, os.path.join(tmp, f"n{n}"))
                r["round"] = round_index
                report["runs"].append(r)
                print(f"bench_sweep: round {round_index} N={n}: {r['points']} points in {r['wall_s']} s = "
                      f"{r['runs_per_minute']} runs/min", file=sys.stderr)
    summary = {}
    for n in a.concurrency:
        rates = [r["runs_per_minute"] for r in report["runs"] if r["concurrency"] == n]
        summary[str(n)] = {"runs_per_minute_median": round(statistics.median(rates), 2), "rounds": rates}
    base = summary[str(a.concurrency[0])]["runs_per_minute_median"]
    for n in a.concurrency:
        summary[str(n)]["speedup_vs_first"] = round(summary[str(n)]["runs_per_minute_median"] / base, 3)
    report["summary"] = summary
    report["machine"]["loadavg_at_end"] = [round(x, 2) for x in os.getloadavg()]
    text = json.dumps(report, indent=1)
    print(text)
    if a.json:
        with open(a.json, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
