#!/usr/bin/python3
"""Figures of a sweep folder (what `ntv sweep` writes): heat maps and curves of its metrics over its axes.

    scripts/plot_sweep.py runs/sweeps/NAME          # the plots the sweep file asks for (else a default)
    scripts/plot_sweep.py DIR --metric e --x kp --y kv

Reads DIR/sweep.json (the axes, metrics and plots) and DIR/sweep.csv. A plot with x and y is a heat map (one
panel per combination of the other axes); with x only, curves (one per combination of the other axes). The
seed axis is averaged (curves show the min-max band over seeds). Points without a number (failed, refused,
missing, diverged) are grey cells marked with their status, or gaps in a curve. Writes
DIR/sweep_<metric>_<x>[_<y>].png. Uses Debian's python3-matplotlib.
"""

import argparse
import csv
import itertools
import json
import math
import os
import re
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_PANELS = 12


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def load(folder):
    with open(os.path.join(folder, "sweep.json")) as f:
        sweep = json.load(f)
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    return sweep, rows


def default_plots(sweep):
    varying = [a["name"] for a in sweep["axes"] if len(a["values"]) > 1 and a["kind"] != "seeds"]
    plots = []
    for m in sweep["metrics"]:
        if len(varying) >= 2:
            plots.append({"metric": m["name"], "x": varying[0], "y": varying[1]})
        elif varying:
            plots.append({"metric": m["name"], "x": varying[0], "y": ""})
    return plots


def others(sweep, used):
    """The axes that make panels or curves: those with more than one value, not used, not the seeds."""
    return [a for a in sweep["axes"] if a["name"] not in used and len(a["values"]) > 1 and a["kind"] != "seeds"]


def mean_over_seeds(rows, metric, fixed):
    values, statuses = [], []
    for r in rows:
        if all(r[k] == v for k, v in fixed.items()):
            v = number(r.get(metric))
            statuses.append(r["status"])
            if v is not None:
                values.append(v)
    return values, statuses


def title_of(sweep):
    return "\n".join(textwrap.wrap(sweep.get("title") or sweep["name"], 90))


def heat_map(sweep, rows, plot, out):
    axes = {a["name"]: a for a in sweep["axes"]}
    ax_x, ax_y = axes[plot["x"]], axes[plot["y"]]
    rest = others(sweep, {plot["x"], plot["y"]})
    combos = list(itertools.product(*[a["values"] for a in rest]))[:MAX_PANELS]
    cols = min(3, len(combos))
    nrows = math.ceil(len(combos) / cols)
    width = max(5.2, 0.8 * len(ax_x["values"]) + 2.5)
    fig, grid = plt.subplots(nrows, cols, figsize=(width * cols, 4.2 * nrows), squeeze=False, layout="constrained")
    finite = [number(r.get(plot["metric"])) for r in rows]
    finite = [v for v in finite if v is not None]
    vmin, vmax = (min(finite), max(finite)) if finite else (0.0, 1.0)
    log = bool(finite) and vmin > 0 and vmax / vmin > 100
    norm = matplotlib.colors.LogNorm(vmin, vmax) if log else matplotlib.colors.Normalize(vmin, vmax)
    image = None
    for i, combo in enumerate(combos):
        ax = grid[i // cols][i % cols]
        fixed_rest = {a["name"]: v for a, v in zip(rest, combo)}
        data = [[math.nan] * len(ax_x["values"]) for _ in ax_y["values"]]
        for yi, yv in enumerate(ax_y["values"]):
            for xi, xv in enumerate(ax_x["values"]):
                values, statuses = mean_over_seeds(rows, plot["metric"], dict(fixed_rest, **{plot["x"]: xv, plot["y"]: yv}))
                if values and len(values) == len(statuses):
                    data[yi][xi] = sum(values) / len(values)
                    if len(ax_x["values"]) * len(ax_y["values"]) <= 100:
                        dark = norm(data[yi][xi]) < 0.6  # viridis is dark below about 60 %
                        ax.text(xi, yi, f"{data[yi][xi]:.3g}", ha="center", va="center", fontsize=7,
                                color="w" if dark else "k")
                else:
                    bad = [s for s in statuses if s != "ok"] or ["no value"]
                    ax.text(xi, yi, "\n".join(sorted(set(bad))), ha="center", va="center", fontsize=7, color="k")
        ax.set_facecolor("#cccccc")
        image = ax.imshow(data, origin="lower", aspect="auto", cmap="viridis", norm=norm)
        ax.set_xticks(range(len(ax_x["values"])), ax_x["labels"], rotation=45, ha="right", fontsize=7)
        ax.set_yticks(range(len(ax_y["values"])), ax_y["labels"], fontsize=7)
        ax.set_xlabel(plot["x"])
        ax.set_ylabel(plot["y"])
        if fixed_rest:
            ax.set_title(", ".join(f"{k}={v}" for k, v in fixed_rest.items()), fontsize=8)
    for j in range(len(combos), nrows * cols):
        grid[j // cols][j % cols].axis("off")
    if image is not None:
        fig.colorbar(image, ax=grid.ravel().tolist(), label=plot["metric"])
    seeds = [a for a in sweep["axes"] if a["kind"] == "seeds" and len(a["values"]) > 1]
    fig.suptitle(title_of(sweep) + (f": mean over {len(seeds[0]['values'])} seeds" if seeds else ""), fontsize=10)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def curves(sweep, rows, plot, out):
    axes = {a["name"]: a for a in sweep["axes"]}
    ax_x = axes[plot["x"]]
    xs = [number(v) for v in ax_x["values"]]
    numeric = all(v is not None for v in xs)
    positions = xs if numeric else list(range(len(ax_x["values"])))
    rest = others(sweep, {plot["x"]})
    fig, ax = plt.subplots(figsize=(7, 4.5), layout="constrained")
    for combo in list(itertools.product(*[a["values"] for a in rest]))[:MAX_PANELS]:
        fixed_rest = {a["name"]: v for a, v in zip(rest, combo)}
        mean, low, high = [], [], []
        for position, xv in zip(positions, ax_x["values"]):
            values, statuses = mean_over_seeds(rows, plot["metric"], dict(fixed_rest, **{plot["x"]: xv}))
            ok = values and len(values) == len(statuses)
            mean.append(sum(values) / len(values) if ok else math.nan)
            low.append(min(values) if ok else math.nan)
            high.append(max(values) if ok else math.nan)
            bad = sorted({st for st in statuses if st != "ok"})
            if bad:  # marked at the bottom of the plot: a gap in a curve is not a small value
                ax.annotate("\n".join(bad), (position, 0.02), xycoords=("data", "axes fraction"), color="red",
                            ha="center", va="bottom", fontsize=7)
        label = ", ".join(f"{k}={v}" for k, v in fixed_rest.items()) or plot["metric"]
        line, = ax.plot(positions, mean, marker="o", label=label)
        if low != high:
            ax.fill_between(positions, low, high, color=line.get_color(), alpha=0.2)
    if ax_x["kind"] == "log":
        ax.set_xscale("log")
    finite = [v for v in (number(r.get(plot["metric"])) for r in rows) if v is not None]
    if finite and min(finite) > 0 and max(finite) / min(finite) > 1000:
        ax.set_yscale("log")
    if not numeric:
        ax.set_xticks(positions, ax_x["labels"], rotation=30, ha="right", fontsize=7)
    ax.set_xlabel(plot["x"])
    ax.set_ylabel(plot["metric"])
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title_of(sweep), fontsize=10)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def file_name(plot):
    parts = [plot["metric"], plot["x"]] + ([plot["y"]] if plot.get("y") else [])
    return "sweep_" + "_".join(re.sub(r"[^A-Za-z0-9._-]+", "-", p) for p in parts) + ".png"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("folder")
    p.add_argument("--metric")
    p.add_argument("--x")
    p.add_argument("--y", default="")
    a = p.parse_args()
    sweep, rows = load(a.folder)
    plots = [{"metric": a.metric, "x": a.x, "y": a.y}] if a.metric else (sweep["plots"] or default_plots(sweep))
    names = {ax["name"] for ax in sweep["axes"]}
    for plot in plots:
        if plot["x"] not in names or (plot.get("y") and plot["y"] not in names):
            sys.exit(f"plot_sweep: no axis {plot['x']!r} / {plot.get('y')!r} in this sweep")
        out = os.path.join(a.folder, file_name(plot))
        (heat_map if plot.get("y") else curves)(sweep, rows, plot, out)
        print(out)


if __name__ == "__main__":
    main()
