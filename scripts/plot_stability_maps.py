#!/usr/bin/python3
"""Draws the stability maps that `ntv experiment NAME --map` computes, as heat maps.

    scripts/plot_stability_maps.py MAPS_DIR     reads MAPS_DIR/<subject>.json, writes MAPS_DIR/map_*.png

Per subject: map_<subject>_rates.png (rows: the discretizations of the adaptive law, columns: the sampling
rate) and one map_<subject>_<map>.png per two-dimensional map (rows: 1/alpha, f or the state delay). Colour: the
claim's figure (worst max |e| after the transient, log scale; grey: a run diverged); a tick marks a cell where the
claim holds, a cross where it does not. The thesis's own point (its rate and values) has a red frame.
Uses only Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import glob
import json
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import colors, ticker  # noqa: E402


def rate_label(r):
    return f"{r / 1000:g}k" if r >= 1000 else f"{r:g}"


def heat(ax, cells, rates, ys, y_labels, title, thesis_rate, thesis_ys, figure_name):
    figs = np.array([[c["figure"] if c["figure"] is not None else np.nan for c in row] for row in cells], float)
    holds = np.array([[c["holds"] for c in row] for row in cells], bool)
    finite = figs[np.isfinite(figs) & (figs > 0)]
    vmin = finite.min() if finite.size else 1e-3
    vmax = finite.max() if finite.size else 1.0
    if vmax <= vmin:
        vmax = vmin * 10
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("#b0b0b0")
    data = np.ma.masked_invalid(np.where(figs > 0, figs, np.nan))
    im = ax.imshow(data, aspect="auto", origin="lower", cmap=cmap, norm=colors.LogNorm(vmin=vmin, vmax=vmax))
    for i in range(holds.shape[0]):
        for j in range(holds.shape[1]):
            ax.text(j, i, "\u2713" if holds[i, j] else "\u00d7", ha="center", va="center", fontsize=8,
                    color="white" if not np.isfinite(figs[i, j]) or figs[i, j] < math.sqrt(vmin * vmax) else "black")
    ax.set_xticks(range(len(rates)))
    ax.set_xticklabels([rate_label(r) for r in rates], rotation=45, fontsize=8)
    ax.set_yticks(range(len(ys)))
    ax.set_yticklabels(y_labels, fontsize=8)
    ax.set_xlabel("sampling rate [Hz]")
    ax.set_title(title, fontsize=9)
    if thesis_rate:
        cols = [j for j, r in enumerate(rates) if abs(r - thesis_rate) < 1e-6 * thesis_rate]
        rows = [i for i, y in enumerate(ys) if any(abs(y - t) < 1e-9 for t in thesis_ys)] if thesis_ys else range(len(ys))
        for j in cols:
            for i in rows:
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="red", linewidth=2))
    cb = plt.colorbar(im, ax=ax)
    cb.ax.yaxis.set_minor_formatter(ticker.LogFormatterSciNotation(labelOnlyBase=False, minor_thresholds=(2, 0.5)))
    cb.ax.tick_params(which="both", labelsize=7)
    cb.set_label(figure_name + "\n(grey: diverged)", fontsize=8)


def figure_name(subject):
    if subject == "7.5":
        return "max(estimate error / 1 %, |e2| / 1e-3)"
    if subject == "robot_mrac":
        return "max |e| over the task [rad]"
    return "worst max |e| after the transient [rad]"


def draw(path):
    with open(path) as f:
        j = json.load(f)
    subject = j["subject"]
    out_dir = os.path.dirname(path)
    rates = j["rates"]
    written = []
    scans = j["scans"]
    ys = list(range(len(scans)))
    labels = [s["integration"] for s in scans]
    fig, ax = plt.subplots(figsize=(9, 1.2 + 0.45 * len(scans)))
    source = j.get("rate_source", "")
    heat(ax, [s["checks"] for s in scans], rates, ys, labels,
         f"{subject}: {j['claim']}\nthesis rate: " + (f"{j['thesis_rate']:g} Hz, {source}" if j["thesis_rate"] else source),
         j["thesis_rate"], None, figure_name(subject))
    fig.tight_layout()
    name = os.path.join(out_dir, f"map_{subject}_rates.png")
    fig.savefig(name, dpi=90)
    plt.close(fig)
    written.append(name)
    for m in j["maps"]:
        fig, ax = plt.subplots(figsize=(9, 1.2 + 0.4 * len(m["ys"])))
        heat(ax, m["cells"], rates, m["ys"], [f"{y:g}" for y in m["ys"]],
             f"{subject}: {m['y_name']} x rate, {m['integration']}", j["thesis_rate"], m["thesis_ys"], figure_name(subject))
        ax.set_ylabel(m["y_name"], fontsize=8)
        fig.tight_layout()
        name = os.path.join(out_dir, f"map_{subject}_{m['name']}.png")
        fig.savefig(name, dpi=90)
        plt.close(fig)
        written.append(name)
    return written


def main(argv):
    if len(argv) != 2 or not os.path.isdir(argv[1]):
        print(__doc__, file=sys.stderr)
        return 2
    for path in sorted(glob.glob(os.path.join(argv[1], "*.json"))):
        for name in draw(path):
            print(name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
