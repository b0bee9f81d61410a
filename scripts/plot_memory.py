#!/usr/bin/python3
"""Plots the resident memory of every node over a run (a soak), from the launcher's memory.csv, and prints
each node's growth as JSON.

    scripts/plot_memory.py RUN_DIR [--title TEXT]

memory.csv (written by ntv launch every 2 s of wall time): wall_s, sim_time, node, pid, rss_kb, hwm_kb; a
restarted node is a series of its own ("controller#2"). Writes RUN_DIR/memory.png. The growth is judged after
start-up: from the sample at a quarter of the node's series to its last one (the first quarter is where
buffers, discovery and the allocator's arenas fill), and over the second half, and it is given per hour of
simulated time so runs of different lengths compare. Uses Debian's python3-matplotlib.
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_series(path):
    series = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            try:
                sample = (float(row["sim_time"]), float(row["wall_s"]), int(row["rss_kb"]), int(row["hwm_kb"]))
            except (KeyError, ValueError) as e:
                sys.exit(f"plot_memory: {path}: bad row {row}: {e}")
            series.setdefault(row["node"], []).append(sample)
    if not series:
        sys.exit(f"plot_memory: {path} has no samples")
    return series


def growth(samples):
    """RSS growth (kB) from the sample at a quarter of the series and from its middle to the last."""
    n = len(samples)
    quarter, half, last = samples[n // 4], samples[n // 2], samples[-1]
    span_h = (last[0] - quarter[0]) / 3600.0
    after_startup = last[2] - quarter[2]
    return {
        "samples": n,
        "first_rss_kb": samples[0][2],
        "last_rss_kb": last[2],
        "peak_rss_kb": max(s[3] for s in samples),
        "growth_after_startup_kb": after_startup,
        "second_half_growth_kb": last[2] - half[2],
        "growth_kb_per_sim_hour": round(after_startup / span_h, 1) if span_h > 0 else None,
        "sim_time_s": [samples[0][0], last[0]],
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    series = read_series(os.path.join(a.run_dir, "memory.csv"))
    report = {node: growth(s) for node, s in sorted(series.items())}

    fig, ax = plt.subplots(figsize=(10, 5))
    for node, s in sorted(series.items()):
        ax.plot([x[0] for x in s], [x[2] / 1024.0 for x in s], label=node)
    ax.set_xlabel("simulated time [s]")
    ax.set_ylabel("resident memory (VmRSS) [MiB]")
    ax.set_ylim(bottom=0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right")
    ax.set_title(a.title or f"node memory over the run ({os.path.basename(os.path.normpath(a.run_dir))})")
    fig.tight_layout()
    out = os.path.join(a.run_dir, "memory.png")
    fig.savefig(out, dpi=110)
    print(json.dumps(report, indent=1))
    print(f"plot_memory: wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
