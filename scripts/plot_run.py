#!/usr/bin/python3
"""Plots one run: joint positions and the reference, tracking error, torques and, when the run had an
estimator, the parameter estimates, from the files of a run folder.

    scripts/plot_run.py RUN_DIR [--title TEXT]

RUN_DIR holds plant.csv (plant_node --log) and optionally reference.csv (written by ntv launch: step, t,
q_d1..), commands.csv (controller_node --log-commands) and estimates.csv (estimator_node --log). Writes
RUN_DIR/run.png. Uses Debian's python3-matplotlib (no network, no pip).
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_run: {path} has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0].keys() if _numeric(rows[0][k])}


def _numeric(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def joints(columns, prefix):
    n = 1
    while f"{prefix}{n}" in columns:
        n += 1
    return n - 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir")
    ap.add_argument("--title", default="")
    ap.add_argument("--reference", default="", help="sine:F (q_d = 1 + sin 2 pi F t) or cosine:F (1 - cos F pi t)")
    args = ap.parse_args()
    plant = read_csv(os.path.join(args.run_dir, "plant.csv"))
    n = joints(plant, "q_true")
    t = plant["t"]
    reference = None
    cpath = os.path.join(args.run_dir, "commands.csv")
    if os.path.exists(cpath):
        c = read_csv(cpath)
        if joints(c, "q_d") == n:
            by_step = {int(s): i for i, s in enumerate(c["step"])}
            idx = [by_step.get(int(s)) for s in plant["step"]]
            reference = [[c[f"q_d{j + 1}"][i] if i is not None else float("nan") for i in idx] for j in range(n)]
    rpath = os.path.join(args.run_dir, "reference.csv")
    if reference is None and os.path.exists(rpath):
        r = read_csv(rpath)
        if joints(r, "q_d") == n and len(r["t"]) == len(t):
            reference = [r[f"q_d{j + 1}"] for j in range(n)]
    if args.reference:
        kind, f = args.reference.split(":")
        f = float(f)
        qd = [1 + math.sin(2 * math.pi * f * x) if kind == "sine" else 1 - math.cos(f * math.pi * x) for x in t]
        reference = [qd for _ in range(n)]
    estimates = None
    epath = os.path.join(args.run_dir, "estimates.csv")
    if os.path.exists(epath):
        with open(epath, newline="") as f:
            if len(f.readlines()) > 1:
                estimates = read_csv(epath)
    rows = (3 if reference else 2) + (1 if estimates else 0)
    fig, axes = plt.subplots(rows, 1, figsize=(9, 3.2 * rows), sharex=True)
    ax = axes[0]
    for j in range(n):
        ax.plot(t, plant[f"q_true{j + 1}"], label=f"q{j + 1}")
        if reference:
            ax.plot(t, reference[j], "--", label=f"q_d{j + 1}")
    ax.set_ylabel("joint position [rad]")
    ax.legend(loc="best", fontsize="small")
    ax.grid(True, alpha=0.3)
    if reference:
        ax = axes[1]
        for j in range(n):
            ax.plot(t, [r - q for r, q in zip(reference[j], plant[f"q_true{j + 1}"])], label=f"e{j + 1} = q_d{j + 1} - q{j + 1}")
        ax.set_ylabel("tracking error [rad]")
        ax.legend(loc="best", fontsize="small")
        ax.grid(True, alpha=0.3)
    ax = axes[2 if reference else 1]
    for j in range(n):
        ax.plot(t, plant[f"tau{j + 1}"], label=f"tau{j + 1}")
    ax.set_ylabel("applied torque [N m]")
    if estimates:
        ax.legend(loc="best", fontsize="small")
        ax.grid(True, alpha=0.3)
        ax = axes[-1]
        k = joints(estimates, "zeta")
        for i in range(k):
            ax.plot(estimates["sim_time"], estimates[f"zeta{i + 1}"], label=f"estimate {i + 1}")
        ax.set_ylabel("parameter estimates\n[kg, kg m, kg m^2]")
    ax.set_xlabel("time [s]")
    ax.legend(loc="best", fontsize="small")
    ax.grid(True, alpha=0.3)
    fig.suptitle(args.title or os.path.basename(os.path.normpath(args.run_dir)))
    fig.tight_layout()
    out = os.path.join(args.run_dir, "run.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
