#!/usr/bin/python3
"""Draws the figures of one thesis experiment from the folder `ntv experiment` writes, so a reader can put them
next to the thesis's figures (Sections 5.1, 5.3, 5.4, 6.5 and 7.5).

    scripts/plot_experiment.py EXPERIMENT_DIR        writes EXPERIMENT_DIR/fig_*.png, prints each path
    scripts/plot_experiment.py --check PNG [PNG...]  exit 0 only if every PNG decodes and is not blank

EXPERIMENT_DIR/experiment.json names the plot KIND ("plot") and the runs; each run folder (relative to
EXPERIMENT_DIR) is either a robot run (plant.csv, reference.csv, optionally estimates.csv and summary.json) or an
in-process run (series.csv: time,y_plant,y_model,error,control,reference,<parameters...>). KINDs and files:

    mrac_siso    fig_siso_<run dir>.png per run (y vs y_m, e, u and r, parameters); fig_siso_errors.png (all runs)
    step_family  fig_step_<setting>.png: q2 (upper) and q1 (lower) of every run of one setting, 45 deg dashed
    tracking     fig_tracking_<run dir>.png per run: q_true vs q_d per joint, errors, torques (+ noise q1 - q_true1)
    phase        fig_phase_errors.png, fig_phase_plane.png, fig_phase_torques.png (without/with training)
    estimates    fig_estimates_parameters.png, fig_estimates_link2_error.png, fig_estimates_joint_errors.png

(<setting> is the run's "setting" with non-alphanumerics as '_', or "runs" when it is empty.) Optional fields used
when present: experiment.json "parameter_names", "parameter_units", "true_parameters", "events"
([{"t": 3.0, "label": "m2: 5 -> 10 kg"}]); per run "figure" (e.g. "Fig. 6.4") and "events"; a run's
summary.json "tracking.transient_s" (max |e| is reported after it), "tracking.finite", "duration", "failure",
"mrac.diverged", "mrac.divergence_time", "mrac.claimed_bound" (drawn as +-bound). Missing files, empty or NaN
series and diverged runs give notes in the figures, not tracebacks; exit 2 only for a bad experiment.json.
Uses only Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os
import re
import sys
import textwrap

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

# Labels come from experiment.json (run labels, claims that may quote the thesis): a '$' must print as itself,
# not start TeX math that could fail to parse when the figure is drawn.
matplotlib.rcParams["text.parse_math"] = False
# Each KIND builds all its figures before they are saved and closed (one per run for some KINDs).
matplotlib.rcParams["figure.max_open_warning"] = 0

STEP_TARGET_RAD = math.radians(45.0)  # Section 6.5.1: q1 = q2 = 0 -> 45 deg
# A robot run counts as diverged once a joint is further from its reference than this many reference spans (or
# pi, whichever is larger): well beyond any overshoot of a stable response, so only run-away motion is flagged.
DIVERGENCE_SPANS = 4.0
# Values drawn beyond this many axis spans outside the limits are clipped, so huge numbers of a diverged run
# cannot overflow the renderer; the line still leaves the axes where the run blew up.
CLIP_SPANS = 10.0
DPI = 110


class InputError(Exception):
    """experiment.json is missing or malformed (the only condition that stops the script)."""


# ----------------------------------------------------------------------------------------------------------------
# Reading


def read_table(path):
    """Reads a CSV with a header into {column: float array}. Returns (table or None, note or "").

    Cells that are not numbers become NaN; rows with the wrong number of fields (e.g. a truncated last line of a
    killed run) are skipped and counted in the note."""
    if not os.path.exists(path):
        return None, f"{os.path.basename(path)} missing"
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        return None, f"{os.path.basename(path)} unreadable ({e})"
    if not rows or not rows[0]:
        return None, f"{os.path.basename(path)} empty"
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if len(r) == len(header)]
    skipped = len(rows) - 1 - len(body)
    table = {}
    for c, name in enumerate(header):
        table[name] = np.array([_to_float(r[c]) for r in body], dtype=float)
    note = f"{os.path.basename(path)}: {skipped} malformed rows skipped" if skipped else ""
    if not body:
        return None, f"{os.path.basename(path)} has no rows"
    return table, note


def _to_float(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_json(path):
    """Returns (object or None, note)."""
    if not os.path.exists(path):
        return None, ""
    try:
        with open(path) as f:
            return json.load(f), ""
    except (OSError, ValueError) as e:
        return None, f"{os.path.basename(path)} unreadable ({e})"


def sample_period(t):
    """Median spacing of the finite, increasing time stamps (NaN if there are fewer than two)."""
    steps = np.diff(t[np.isfinite(t)])
    steps = steps[steps > 0]
    return float(np.median(steps)) if steps.size else math.nan


def field(obj, *keys):
    """obj[k1][k2]... or None when any level is missing or not an object."""
    for key in keys:
        if not isinstance(obj, dict):
            return None
        obj = obj.get(key)
    return obj


def numbered(table, prefix):
    """Names prefix1, prefix2, ... present in table, in order."""
    names = []
    while table is not None and f"{prefix}{len(names) + 1}" in table:
        names.append(f"{prefix}{len(names) + 1}")
    return names


class Run:
    """One run of the experiment: its metadata from experiment.json and whatever of its files could be read."""

    def __init__(self, exp_dir, spec, index):
        self.index = index
        self.label = str(spec.get("label") or spec.get("dir") or f"run {index}")
        self.dir = str(spec.get("dir") or "")
        self.setting = str(spec.get("setting") or "")
        self.group = str(spec.get("group") or "")
        self.figure = str(spec.get("figure") or "")
        self.events = spec.get("events") if isinstance(spec.get("events"), list) else []
        self.path = os.path.join(exp_dir, self.dir)
        self.notes = []
        self.kind = None  # "robot", "series" or None (no usable data)
        self.plant = self.reference = self.estimates = self.series = None
        self.diverged_at = None  # time [s] from which the run is run-away, or None
        self.trusted = None  # number of leading samples before divergence
        self.end_time = math.nan
        self.summary, note = read_json(os.path.join(self.path, "summary.json"))
        self._note(note)
        if not self.dir or not os.path.isdir(self.path):
            self.notes.append(f"folder '{self.dir}' missing")
            return
        if os.path.exists(os.path.join(self.path, "plant.csv")):
            self._load_robot()
        elif os.path.exists(os.path.join(self.path, "series.csv")):
            self._load_series()
        else:
            self.notes.append("no plant.csv or series.csv")
        self._summary_notes()

    def _note(self, note):
        if note:
            self.notes.append(note)

    # Robot runs ------------------------------------------------------------------------------------------------
    def _load_robot(self):
        self.plant, note = read_table(os.path.join(self.path, "plant.csv"))
        self._note(note)
        if self.plant is None or "t" not in self.plant:
            if self.plant is not None:
                self.notes.append("plant.csv has no column t")
            self.plant = None
            return
        joints = numbered(self.plant, "q_true") or numbered(self.plant, "q")
        if not joints:
            self.notes.append("plant.csv has no joint columns")
            self.plant = None
            return
        self.kind = "robot"
        self.n = len(joints)
        t = self.plant["t"]
        self.t = t
        self.q_true = [self._col(self.plant, f"q_true{j}", f"q{j}") for j in range(1, self.n + 1)]
        self.q = [self._col(self.plant, f"q{j}", f"q_true{j}") for j in range(1, self.n + 1)]
        self.qd_true = [self._col(self.plant, f"qd_true{j}", f"qd{j}") for j in range(1, self.n + 1)]
        self.tau = [self._col(self.plant, f"tau{j}") for j in range(1, self.n + 1)]
        self.hold = self.plant.get("hold")
        self.q_d = self.qd_d = None
        reference, note = read_table(os.path.join(self.path, "reference.csv"))
        self._note(note)
        if reference is not None and len(numbered(reference, "q_d")) >= self.n:
            self.q_d = [self._aligned(reference, f"q_d{j}") for j in range(1, self.n + 1)]
            if len(numbered(reference, "qd_d")) >= self.n:
                self.qd_d = [self._aligned(reference, f"qd_d{j}") for j in range(1, self.n + 1)]
        elif reference is not None:
            self.notes.append("reference.csv lacks q_d columns")
        self.estimates, note = read_table(os.path.join(self.path, "estimates.csv"))
        if os.path.exists(os.path.join(self.path, "estimates.csv")):
            self._note(note)
        finite = t[np.isfinite(t)]
        self.end_time = float(finite[-1]) if finite.size else math.nan
        self._find_robot_divergence()

    def _col(self, table, name, fallback=None):
        if name in table:
            return table[name]
        if fallback and fallback in table:
            return table[fallback]
        return np.full(len(self.t), math.nan)

    def _aligned(self, reference, name):
        """The reference column on the plant's rows: by step when both have one, else row by row."""
        values = reference[name]
        if "step" in reference and "step" in self.plant:
            where = {int(s): i for i, s in enumerate(reference["step"]) if np.isfinite(s)}
            idx = [where.get(int(s), -1) if np.isfinite(s) else -1 for s in self.plant["step"]]
            out = np.array([values[i] if i >= 0 else math.nan for i in idx])
        else:
            out = np.full(len(self.t), math.nan)
            m = min(len(out), len(values))
            out[:m] = values[:m]
        return out

    def errors(self):
        """e_j = q_d_j - q_true_j (the thesis's sign), or None without a reference."""
        if self.q_d is None:
            return None
        return [self.q_d[j] - self.q_true[j] for j in range(self.n)]

    def error_rates(self):
        if self.qd_d is None:
            return None
        return [self.qd_d[j] - self.qd_true[j] for j in range(self.n)]

    def reference_span(self):
        if self.q_d is None:
            return 1.0
        values = np.concatenate(self.q_d)
        values = values[np.isfinite(values)]
        return max(float(np.ptp(values)) if values.size else 0.0, 0.1)

    def _find_robot_divergence(self):
        bad = ~np.isfinite(self.t)
        for j in range(self.n):
            bad |= ~np.isfinite(self.q_true[j]) | ~np.isfinite(self.tau[j])
        e = self.errors()
        if e is not None:
            limit = max(DIVERGENCE_SPANS * self.reference_span(), math.pi)
            for ej in e:
                bad |= np.abs(np.nan_to_num(ej, nan=0.0)) > limit
        else:
            for qj in self.q_true:
                bad |= np.abs(np.nan_to_num(qj, nan=0.0)) > 100.0
        self._set_divergence(bad, self.t)

    def _set_divergence(self, bad, t):
        hits = np.flatnonzero(bad)
        if hits.size:
            k = int(hits[0])
            self.trusted = k
            earlier = t[:k + 1][np.isfinite(t[:k + 1])]
            self.diverged_at = float(earlier[-1]) if earlier.size else 0.0
        else:
            self.trusted = len(t)

    # In-process runs -------------------------------------------------------------------------------------------
    def _load_series(self):
        self.series, note = read_table(os.path.join(self.path, "series.csv"))
        self._note(note)
        if self.series is None:
            return
        s = self.series
        if "time" not in s:
            self.notes.append("series.csv has no column time")
            self.series = None
            return
        self.kind = "series"
        self.t = s["time"]
        nan = np.full(len(self.t), math.nan)
        self.y = s.get("y_plant", nan)
        self.y_m = s.get("y_model", nan)
        self.e = s["error"] if "error" in s else self.y - self.y_m
        self.u = s.get("control", nan)
        self.r = s.get("reference", nan)
        known = {"time", "y_plant", "y_model", "error", "control", "reference"}
        self.parameters = [name for name in s if name not in known]
        finite = self.t[np.isfinite(self.t)]
        self.end_time = float(finite[-1]) if finite.size else math.nan
        ym = self.y_m[np.isfinite(self.y_m)]
        limit = DIVERGENCE_SPANS * max(float(np.ptp(ym)) if ym.size else 0.0, 1.0)
        bad = ~np.isfinite(self.y) | ~np.isfinite(self.e) | (np.abs(np.nan_to_num(self.e)) > limit)
        self._set_divergence(bad, self.t)

    def _summary_notes(self):
        s = self.summary
        if field(s, "failure"):
            self.notes.append(f"failure: {field(s, 'failure')}")
        t_div = field(s, "mrac", "divergence_time")
        diverged = field(s, "mrac", "diverged") is True or field(s, "tracking", "finite") is False
        if diverged and isinstance(t_div, (int, float)):
            # The in-process loop stops at divergence: its own time is more exact than what the rows show.
            self.diverged_at = float(t_div) if self.diverged_at is None else min(self.diverged_at, float(t_div))
        elif diverged and self.diverged_at is None:
            self.diverged_at = self.end_time if math.isfinite(self.end_time) else 0.0
        duration = field(s, "duration")
        if self.kind and self.diverged_at is None and isinstance(duration, (int, float)):
            dt = sample_period(self.t)
            if math.isfinite(dt) and math.isfinite(self.end_time) and self.end_time < duration - 2.5 * dt:
                self.notes.append(f"stopped at t = {self.end_time:.3g} s")

    # Presentation ----------------------------------------------------------------------------------------------
    @property
    def usable(self):
        return self.kind is not None

    def status(self):
        """Short text about divergence and problems, for legends and notes."""
        parts = []
        if self.diverged_at is not None:
            parts.append(f"diverged at t = {self.diverged_at:.3g} s")
        parts += self.notes
        return "; ".join(parts)

    def legend_label(self, extra=""):
        status = self.status()
        text = self.label + (f" ({extra})" if extra else "")
        return text + (f" - {status}" if status else "")

    def slug(self):
        return re.sub(r"[^A-Za-z0-9]+", "_", self.dir or f"run_{self.index:02d}").strip("_") or f"run_{self.index}"

    def transient(self):
        value = field(self.summary, "tracking", "transient_s")
        return float(value) if isinstance(value, (int, float)) and math.isfinite(value) else 0.0

    def max_abs_after_transient(self, values):
        mask = np.isfinite(values) & (self.t >= self.transient())
        if self.trusted is not None and self.diverged_at is not None:
            mask[self.trusted:] = False
        return float(np.max(np.abs(values[mask]))) if mask.any() else math.nan

    def max_error_text(self, values, symbol="e", unit=""):
        """'max |e| after 2 s = 0.031 rad' (the transient of summary.json, as the runner's claims use it)."""
        value = self.max_abs_after_transient(values)
        after = f" after {self.transient():g} s" if self.transient() > 0 else ""
        number = f"{value:.3g}{' ' + unit if unit else ''}" if math.isfinite(value) else "n/a"
        return f"max |{symbol}|{after} = {number}"


def load_experiment(exp_dir):
    path = os.path.join(exp_dir, "experiment.json")
    if not os.path.isfile(path):
        raise InputError(f"{path} does not exist")
    try:
        with open(path) as f:
            meta = json.load(f)
    except (OSError, ValueError) as e:
        raise InputError(f"{path} is not valid JSON: {e}") from e
    if not isinstance(meta, dict):
        raise InputError(f"{path}: expected an object at the top level")
    specs = meta.get("runs")
    if not isinstance(specs, list) or not all(isinstance(r, dict) for r in specs):
        raise InputError(f"{path}: 'runs' must be a list of objects")
    runs = [Run(exp_dir, spec, i) for i, spec in enumerate(specs)]
    # A run that ends clearly before the others (and did not diverge) stopped early: say so.
    ends = [r.end_time for r in runs if r.usable and np.isfinite(r.end_time)]
    if ends:
        longest = max(ends)
        for r in runs:
            if r.usable and r.diverged_at is None and not any("stopped" in n for n in r.notes):
                dt = sample_period(r.t)
                if math.isfinite(dt) and r.end_time < longest - 2.5 * dt:
                    r.notes.append(f"stopped at t = {r.end_time:.3g} s")
    return meta, runs


# ----------------------------------------------------------------------------------------------------------------
# Drawing helpers


class Scaled:
    """Draws lines on one axes and sets its limits from trusted samples only (those before a run diverged), so
    one run-away run does not squash the others; the lines themselves are clipped to a wide band around the
    limits so huge values stay drawable."""

    def __init__(self, ax, scale_x=False, log_y=False):
        self.ax = ax
        self.scale_x = scale_x
        self.log_y = log_y
        self.lines = []
        self.y_bounds = [math.inf, -math.inf]
        self.x_bounds = [math.inf, -math.inf]

    def include(self, y=None, x=None):
        for values, bounds in ((y, self.y_bounds), (x, self.x_bounds)):
            if values is None:
                continue
            v = np.asarray(values, dtype=float).ravel()
            v = v[np.isfinite(v)]
            if self.log_y and bounds is self.y_bounds:
                v = v[v > 0]
            if v.size:
                bounds[0] = min(bounds[0], float(v.min()))
                bounds[1] = max(bounds[1], float(v.max()))

    def plot(self, x, y, trusted=None, **kwargs):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float).copy()
        y[~np.isfinite(y)] = np.nan
        if self.log_y:
            y[y <= 0] = np.nan
        m = len(y) if trusted is None else trusted
        self.include(y[:m], x[:m] if self.scale_x else None)
        line = self.ax.plot(x, y, **kwargs)[0]
        self.lines.append(line)
        return line

    def apply(self):
        y_lim = self._limits(self.y_bounds, self.log_y)
        x_lim = self._limits(self.x_bounds, False) if self.scale_x else None
        for line in self.lines:
            if y_lim is not None:
                line.set_ydata(self._clip(np.asarray(line.get_ydata(), dtype=float), y_lim, self.log_y))
            if x_lim is not None:
                line.set_xdata(self._clip(np.asarray(line.get_xdata(), dtype=float), x_lim, False))
        if y_lim is not None:
            self.ax.set_ylim(*y_lim)
        if x_lim is not None:
            self.ax.set_xlim(*x_lim)

    @staticmethod
    def _limits(bounds, log):
        lo, hi = bounds
        if not (math.isfinite(lo) and math.isfinite(hi)):
            return None
        if log:
            lo = max(lo, hi * 1e-9)
            return (lo / 1.5, hi * 1.5) if hi > lo else (lo / 10, hi * 10)
        span = hi - lo
        if span <= 0:
            # A single trusted value (e.g. a run that diverges right after the first sample) says nothing about
            # the scale: show one unit around it rather than a micro-range.
            span = max(abs(hi) * 0.4, 1.0)
            lo, hi = lo - span / 2, hi + span / 2
        return lo - 0.06 * (hi - lo), hi + 0.06 * (hi - lo)

    @staticmethod
    def _clip(values, lim, log):
        lo, hi = lim
        if log:
            return np.clip(values, lo / 10 ** CLIP_SPANS, hi * 10 ** CLIP_SPANS)
        span = hi - lo
        return np.clip(values, lo - CLIP_SPANS * span, hi + CLIP_SPANS * span)


def decorate(ax, title, xlabel, ylabel, legend=True):
    ax.set_title(title, fontsize="medium")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    if legend:
        ax.legend(loc="best", fontsize="x-small", framealpha=0.8)


def note_axes(ax, text):
    """An axes that only carries a note (e.g. a run folder without data)."""
    ax.axis("off")
    ax.text(0.5, 0.5, "\n".join(textwrap.wrap(text, 90)), ha="center", va="center", fontsize="medium",
            transform=ax.transAxes, bbox={"boxstyle": "round", "facecolor": "#fff3cd", "edgecolor": "#c9a227"})


def no_data_entry(ax, run):
    """Keeps a run without data in an overlay's legend, with the reason."""
    ax.plot([], [], " ", label=f"{run.label} - no data ({run.status() or 'not a robot run'})")


def mark_events(ax, events):
    for i, ev in enumerate(events):
        if isinstance(ev, dict) and isinstance(ev.get("t"), (int, float)):
            ax.axvline(ev["t"], color="0.35", linestyle=":", linewidth=1.2, label=str(ev.get("label", "event")))


def shade_hold(ax, run):
    """Shades the steps in which the plant held its last command (plant.csv hold != 0)."""
    if run.hold is None:
        return
    held = np.nan_to_num(run.hold) != 0
    if not held.any():
        return
    edges = np.flatnonzero(np.diff(np.concatenate([[0], held.astype(int), [0]])))
    t = run.t
    for k, (a, b) in enumerate(zip(edges[::2], edges[1::2])):
        ax.axvspan(t[a], t[min(b, len(t) - 1)], color="orange", alpha=0.25,
                   label="plant hold (no fresh command)" if k == 0 else None)


def run_events(meta, run):
    events = meta.get("events") if isinstance(meta.get("events"), list) else []
    return events + (run.events if run is not None else [])


def figure_refs(meta, run=None):
    if run is not None and run.figure:
        return run.figure
    figs = meta.get("figures")
    if isinstance(figs, list):
        return ", ".join(str(f) for f in figs)
    return str(figs or "")


def claims_footer(meta, width_chars):
    """The experiment's claims and whether they hold, wrapped to the figure width (at most two lines each)."""
    lines = []
    claims = meta.get("claims") if isinstance(meta.get("claims"), list) else []
    for c in claims[:4]:
        if not isinstance(c, dict):
            continue
        verdict = "HOLDS" if c.get("holds") is True else "DOES NOT HOLD" if c.get("holds") is False else "?"
        expected = f" (expected: {c['expected']})" if c.get("expected") else ""
        if c.get("as_expected") is False:
            expected += " UNEXPECTED"
        measured = f" - measured: {c['measured']}" if c.get("measured") else ""
        text = textwrap.shorten(f"[{verdict}{expected}] {c.get('text', '')}{measured}", 2 * width_chars - 4,
                                placeholder=" ...")
        lines += textwrap.wrap(text, width_chars, subsequent_indent="    ")
    if len(claims) > 4:
        lines.append(f"... and {len(claims) - 4} more claims in experiment.json")
    return lines


def new_figure(meta, heading, nrows, ncols=1, width=None, row_height=2.7, run=None, sharex=False, refs=None):
    """A figure with a title block (experiment, what it shows, which thesis figure) and room for the claims."""
    width = width or 7.5 * ncols
    # Characters per line: about 12 per inch for the medium title font, 14 for the x-small monospace footer.
    title_lines = textwrap.wrap(f"{meta.get('id', '?')}: {meta.get('title', '')}", int(12 * width))[:2]
    refs = figure_refs(meta, run) if refs is None else refs
    title_lines += textwrap.wrap(heading + (f"  (compare thesis {refs})" if refs else ""), int(12 * width))
    footer = claims_footer(meta, int(14 * width))
    top = 0.2 * len(title_lines) + 0.1
    bottom = 0.13 * len(footer) + (0.12 if footer else 0.0)
    height = nrows * row_height + top + bottom
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), squeeze=False, sharex=sharex)
    fig.suptitle("\n".join(title_lines), fontsize="medium", y=1 - 0.08 / height)
    if footer:
        fig.text(0.01, 0.01, "\n".join(footer), fontsize="x-small", va="bottom", ha="left", family="monospace")
    # tight_layout makes room for the suptitle itself; the claims footer (a plain text) needs the rect.
    fig._layout_rect = (0, bottom / height, 1, 1)
    return fig, axes


def finish(fig):
    fig.tight_layout(rect=fig._layout_rect)
    return fig


def joint_rows(n):
    """Subplot order: the thesis puts joint two above joint one, so the highest joint comes first."""
    return list(range(n - 1, -1, -1))


JOINT_NAME = {0: "one", 1: "two", 2: "three"}


def joint_title(j):
    return f"joint {JOINT_NAME.get(j, j + 1)}"


# ----------------------------------------------------------------------------------------------------------------
# KIND = mrac_siso (Sections 5.1 and 5.4: Figs 5.1, 5.2, 5.7, 5.8)


def plot_mrac_siso(meta, runs):
    figures = []
    for run in runs:
        name = f"fig_siso_{run.slug()}.png"
        if run.kind != "series":
            fig, axes = new_figure(meta, f"{run.label}", 1, run=run)
            note_axes(axes[0][0], f"{run.label}: no series.csv data ({run.status() or 'robot run'})")
            figures.append((name, finish(fig)))
            continue
        has_params = bool(run.parameters)
        fig, axes = new_figure(meta, f"{run.label}: output, tracking error, control", 3 + has_params, run=run,
                               sharex=True)
        status = run.status()
        suffix = f" - {status}" if status else ""
        ax = axes[0][0]
        s = Scaled(ax)
        # References are drawn on top (zorder): with good tracking they would hide under the actual signal.
        s.plot(run.t, run.y_m, run.trusted, color="k", linestyle="--", label="model output y_m", zorder=3)
        s.plot(run.t, run.y, run.trusted, color="C0", label="plant output y" + suffix)
        s.apply()
        decorate(ax, "plant output vs reference model output", "", "output y [-]")

        ax = axes[1][0]
        s = Scaled(ax)
        s.plot(run.t, run.e, run.trusted, color="C3", label=f"e = y - y_m ({run.max_error_text(run.e)})" + suffix)
        bound = field(run.summary, "mrac", "claimed_bound")
        if isinstance(bound, (int, float)) and math.isfinite(bound):
            for sign in (1, -1):
                ax.axhline(sign * bound, color="0.4", linestyle="--", linewidth=1,
                           label=f"claimed bound |e| = {bound:g}" if sign > 0 else None)
            s.include(y=[-bound, bound])
        s.apply()
        decorate(ax, "tracking error", "", "error e [-]")

        ax = axes[2][0]
        s = Scaled(ax)
        s.plot(run.t, run.u, run.trusted, color="C2", label="control u" + suffix)
        s.plot(run.t, run.r, run.trusted, color="0.5", linestyle=":", label="reference input r (model input)")
        s.apply()
        decorate(ax, "control input", "time [s]" if not has_params else "", "input u, r [-]")

        if has_params:
            ax = axes[3][0]
            s = Scaled(ax)
            for i, p in enumerate(run.parameters):
                s.plot(run.t, run.series[p], run.trusted, color=f"C{i % 10}", label=p)
            s.apply()
            decorate(ax, "adaptive controller parameters", "time [s]", "parameter value [-]")
        figures.append((name, finish(fig)))

    series_runs = [r for r in runs if r.kind == "series"]
    if len(runs) > 1:
        # Linear and logarithmic: a good and an "unacceptable" error differ by orders of magnitude (Figs 5.7/5.8).
        fig, axes = new_figure(meta, "tracking errors of all runs", 2, sharex=True, width=8.5)
        lin, log = Scaled(axes[0][0]), Scaled(axes[1][0], log_y=True)
        for i, run in enumerate(runs):
            if run.kind != "series":
                no_data_entry(axes[0][0], run)
                no_data_entry(axes[1][0], run)
                continue
            lin.plot(run.t, run.e, run.trusted, color=f"C{i % 10}", label=run.legend_label(run.max_error_text(run.e)))
            log.plot(run.t, np.abs(run.e), run.trusted, color=f"C{i % 10}", label=run.legend_label())
        lin.apply()
        axes[1][0].set_yscale("log")
        log.apply()
        decorate(axes[0][0], "tracking error e = y - y_m", "", "error e [-]")
        decorate(axes[1][0], "tracking error magnitude (log scale)", "time [s]", "|e| [-]")
        if not series_runs:
            axes[0][0].text(0.5, 0.5, "no run has series.csv", ha="center", transform=axes[0][0].transAxes)
        figures.append(("fig_siso_errors.png", finish(fig)))
    return figures


# ----------------------------------------------------------------------------------------------------------------
# KIND = step_family (Section 6.5.1: Fig. 6.2, 6.5.2: Fig. 6.3)


def settings_of(runs):
    """Runs grouped by setting, in the order settings first appear."""
    groups = {}
    for run in runs:
        groups.setdefault(run.setting, []).append(run)
    return groups


def joint_count(runs, default=2):
    counts = [r.n for r in runs if r.kind == "robot"]
    return max(counts) if counts else default


def plot_step_family(meta, runs):
    figures = []
    for setting, members in settings_of(runs).items():
        n = joint_count(members)
        name = f"fig_step_{re.sub(r'[^A-Za-z0-9]+', '_', setting).strip('_') or 'runs'}.png"
        heading = ("step responses" + (f", setting '{setting}'" if setting else "")
                   + " (upper: joint two, lower: joint one)")
        fig, axes = new_figure(meta, heading, n, sharex=True, width=8.5)
        reference = next((r for r in members if r.kind == "robot" and r.q_d is not None), None)
        for row, j in enumerate(joint_rows(n)):
            ax = axes[row][0]
            s = Scaled(ax)
            if reference is not None:
                s.plot(reference.t, reference.q_d[j], color="k", linestyle="--", linewidth=1.2,
                       label=f"reference q_d{j + 1}", zorder=3)
            else:
                ax.axhline(STEP_TARGET_RAD, color="k", linestyle="--", linewidth=1.2,
                           label="reference 45 deg = 0.785 rad (no reference.csv)")
                s.include(y=[0.0, STEP_TARGET_RAD])
            for i, run in enumerate(members):
                if run.kind != "robot" or j >= run.n:
                    no_data_entry(ax, run)
                    continue
                s.plot(run.t, run.q_true[j], run.trusted, color=f"C{i % 10}", label=run.legend_label())
            s.apply()
            for ev in run_events(meta, None):
                mark_events(ax, [ev])
            secondary = ax.secondary_yaxis("right", functions=(np.degrees, np.radians))
            secondary.set_ylabel("[deg]")
            decorate(ax, f"{joint_title(j)}: step response q{j + 1}(t)", "time [s]" if row == n - 1 else "",
                     f"q{j + 1} [rad]")
        figures.append((name, finish(fig)))
    return figures


# ----------------------------------------------------------------------------------------------------------------
# KIND = tracking (Sections 6.5.3-6.5.5: Figs 6.4-6.8)


def has_noise(run):
    d = run.q[0] - run.q_true[0]
    d = d[np.isfinite(d)]
    return d.size > 0 and float(np.max(np.abs(d))) > 1e-9


def plot_tracking(meta, runs):
    figures = []
    for run in runs:
        name = f"fig_tracking_{run.slug()}.png"
        if run.kind != "robot":
            fig, axes = new_figure(meta, run.label, 1, run=run)
            note_axes(axes[0][0], f"{run.label}: no robot data ({run.status() or 'not a robot run'})")
            figures.append((name, finish(fig)))
            continue
        events = run_events(meta, run)
        n = run.n
        fig, axes = new_figure(meta, f"{run.label}: tracking (upper rows: joint two, joint one)", n + 2, run=run,
                               sharex=True, width=8.5)
        status = run.status()
        suffix = f" - {status}" if status else ""
        noisy = has_noise(run)
        for row, j in enumerate(joint_rows(n)):
            ax = axes[row][0]
            s = Scaled(ax)
            if run.q_d is not None:
                s.plot(run.t, run.q_d[j], color="k", linestyle="--", linewidth=1.2, label=f"desired q_d{j + 1}",
                       zorder=3)
            s.plot(run.t, run.q_true[j], run.trusted, color=f"C{j}", label=f"actual q{j + 1} (noise-free)" + suffix)
            if noisy and j == 0:
                # Section 6.5.5: "The white noise of one measurement channel is superimposed in the figures."
                s.plot(run.t, run.q[0] - run.q_true[0], run.trusted, color="0.55", linewidth=0.6,
                       label="measurement noise q1 - q_true1")
            s.apply()
            shade_hold(ax, run)
            mark_events(ax, events)
            decorate(ax, f"{joint_title(j)}: position", "", f"q{j + 1} [rad]")

        ax = axes[n][0]
        s = Scaled(ax)
        errors = run.errors()
        if errors is None:
            note_axes(ax, f"{run.label}: no reference.csv, tracking error not available")
        else:
            for j in joint_rows(n):
                s.plot(run.t, errors[j], run.trusted, color=f"C{j}",
                       label=f"e{j + 1} = q_d{j + 1} - q{j + 1} ({run.max_error_text(errors[j], unit='rad')})")
            s.apply()
            shade_hold(ax, run)
            mark_events(ax, events)
            decorate(ax, "tracking errors", "", "error [rad]")

        ax = axes[n + 1][0]
        s = Scaled(ax)
        for j in joint_rows(n):
            s.plot(run.t, run.tau[j], run.trusted, color=f"C{j}", label=f"tau{j + 1}")
        s.apply()
        shade_hold(ax, run)
        mark_events(ax, events)
        decorate(ax, "joint torques", "time [s]", "torque [N m]")
        figures.append((name, finish(fig)))
    return figures


# ----------------------------------------------------------------------------------------------------------------
# KIND = phase (Section 5.3: Figs 5.3-5.6)


def training_groups(runs):
    """(without training, with training) runs, from the run 'group' field; without groups the first run is the
    one without training and the others reuse its parameters."""
    without = [r for r in runs if "without" in r.group.lower()]
    with_ = [r for r in runs if "with" in r.group.lower() and "without" not in r.group.lower()]
    if not without and not with_:
        return runs[:1], runs[1:]
    return without, with_


def plot_phase(meta, runs):
    without, with_ = training_groups(runs)
    n = joint_count(runs)
    shown = without[:1] + with_
    figures = []

    # Tracking errors over time (Fig. 5.3 without training, the time view of Fig. 5.4 with training).
    fig, axes = new_figure(meta, "tracking errors over time (upper: joint two, lower: joint one)", n, sharex=True,
                           width=8.5, refs="Fig. 5.3 without training; Fig. 5.4 with training")
    for row, j in enumerate(joint_rows(n)):
        ax = axes[row][0]
        s = Scaled(ax)
        for i, run in enumerate(shown):
            errors = run.errors() if run.kind == "robot" else None
            if errors is None or j >= run.n:
                no_data_entry(ax, run)
                continue
            tag = "without training" if run in without else "with training"
            s.plot(run.t, errors[j], run.trusted, color=f"C{i % 10}", linestyle="-" if run in with_ else "--",
                   label=run.legend_label(f"{tag}, {run.max_error_text(errors[j], unit='rad')}"))
        s.apply()
        decorate(ax, f"{joint_title(j)}: e{j + 1} = q_d{j + 1} - q{j + 1}", "time [s]" if row == n - 1 else "",
                 f"e{j + 1} [rad]")
    figures.append(("fig_phase_errors.png", finish(fig)))

    # Phase plots e vs e' per joint (Fig. 5.4), one row per group, own limits so both shapes are visible.
    groups = [("without training", without), ("with training", with_)]
    fig, axes = new_figure(meta, "phase plots of the tracking errors (e' = qd_d - qd)", 2, n, width=6.0 * n,
                           row_height=4.2, refs="Fig. 5.4")
    for g, (tag, members) in enumerate(groups):
        for col, j in enumerate(joint_rows(n)):
            ax = axes[g][col]
            s = Scaled(ax, scale_x=True)
            for i, run in enumerate(members):
                errors = run.errors() if run.kind == "robot" else None
                rates = run.error_rates() if run.kind == "robot" else None
                if errors is None or rates is None or j >= run.n:
                    no_data_entry(ax, run)
                    continue
                k = run.trusted
                s.plot(errors[j], rates[j], k, color=f"C{(i + g) % 10}", linewidth=0.9, label=run.legend_label())
                ax.plot(errors[j][:1], rates[j][:1], "o", color=f"C{(i + g) % 10}", markersize=4)
            if not members:
                ax.plot([], [], " ", label=f"no run {tag}")
            s.apply()
            decorate(ax, f"{tag}: {joint_title(j)} (dot = start)", f"e{j + 1} [rad]", f"e'{j + 1} [rad/s]")
    figures.append(("fig_phase_plane.png", finish(fig)))

    # Torques (Fig. 5.6 without training, Fig. 5.5 with training), shared y so the reduction is visible.
    fig, axes = new_figure(meta, "joint torques without (left) and with (right) training", 1, 2, width=14,
                           row_height=3.8, refs="Fig. 5.6 without training, Fig. 5.5 with training")
    scales = []
    for g, (tag, members) in enumerate(groups):
        ax = axes[0][g]
        s = Scaled(ax)
        for i, run in enumerate(members):
            if run.kind != "robot":
                no_data_entry(ax, run)
                continue
            for j in joint_rows(run.n):
                s.plot(run.t, run.tau[j], run.trusted, color=f"C{(2 * i + j) % 10}",
                       linestyle="-" if j == 0 else "--", label=f"tau{j + 1}: {run.legend_label()}")
        if not members:
            ax.plot([], [], " ", label=f"no run {tag}")
        scales.append(s)
    # One y range for both panels: both scalers see every trusted sample.
    for s in scales:
        for other in scales:
            s.include(y=other.y_bounds)
    for g, s in enumerate(scales):
        s.apply()
        decorate(s.ax, f"torques {groups[g][0]}", "time [s]", "torque [N m]")
    figures.append(("fig_phase_torques.png", finish(fig)))
    return figures


# ----------------------------------------------------------------------------------------------------------------
# KIND = estimates (Section 7.5: Fig. 7.2)


def parameter_unit(name, index, meta):
    units = meta.get("parameter_units")
    if isinstance(units, list) and index < len(units) and units[index]:
        return str(units[index])
    low = name.lower()
    if "zz" in low or low.startswith(("i", "t")):
        return "kg m²"
    if low.startswith("m") and "c" in low:
        return "kg m"
    if low.startswith("m"):
        return "kg"
    return "parameter units"


def estimate_time(table):
    for key in ("sim_time", "t", "time"):
        if key in table:
            return table[key]
    return table.get("step", np.arange(len(next(iter(table.values())))))


def plot_estimates(meta, runs):
    figures = []
    k = max((len(numbered(r.estimates, "zeta")) for r in runs if r.kind == "robot"), default=0)
    names = meta.get("parameter_names") if isinstance(meta.get("parameter_names"), list) else []
    truths = meta.get("true_parameters") if isinstance(meta.get("true_parameters"), list) else []

    # Parameter estimates over time, one panel per parameter.
    cols = 2 if k > 1 else 1
    rows = max(1, math.ceil(k / cols))
    fig, axes = new_figure(meta, "parameter estimates (dotted: before the estimate is valid)", rows, cols,
                           width=7.0 * cols, row_height=3.0)
    if k == 0:
        note_axes(axes[0][0], "no run has estimates.csv with zeta columns: "
                  + "; ".join(f"{r.label}: {r.status() or 'no estimates'}" for r in runs))
    for i in range(rows * cols):
        ax = axes[i // cols][i % cols]
        if i >= k:
            if k:
                ax.axis("off")
            continue
        label = str(names[i]) if i < len(names) and names[i] else f"zeta{i + 1}"
        s = Scaled(ax)
        for r_i, run in enumerate(runs):
            table = run.estimates if run.kind == "robot" else None
            if table is None or f"zeta{i + 1}" not in table:
                ax.plot([], [], " ", label=f"{run.label} - no estimates")
                continue
            t = estimate_time(table)
            values = table[f"zeta{i + 1}"]
            valid = np.nan_to_num(table["valid"]) != 0 if "valid" in table else np.ones(len(values), bool)
            shown = np.where(valid, values, np.nan)
            first = t[np.flatnonzero(valid)[0]] if valid.any() else math.nan
            s.plot(t, values, color=f"C{r_i % 10}", linestyle=":", linewidth=0.8)
            s.plot(t, shown, color=f"C{r_i % 10}",
                   label=run.legend_label(f"valid from t = {first:.3g} s" if valid.any() else "never valid"))
        truth = truths[i] if i < len(truths) else None
        if isinstance(truth, (int, float)) and math.isfinite(truth):
            ax.axhline(truth, color="k", linestyle="--", linewidth=1.2, label=f"true value {truth:g}")
            s.include(y=[truth])
        s.apply()
        decorate(ax, f"estimate of {label}", "time [s]", f"{label} [{parameter_unit(label, i, meta)}]")
    figures.append(("fig_estimates_parameters.png", finish(fig)))

    # Link-2 tracking error (Fig. 7.2), linear and logarithmic.
    fig, axes = new_figure(meta, "link-2 tracking error e2 = q_d2 - q2", 2, sharex=True, width=8.5)
    lin, log = Scaled(axes[0][0]), Scaled(axes[1][0], log_y=True)
    for i, run in enumerate(runs):
        errors = run.errors() if run.kind == "robot" else None
        if errors is None or run.n < 2:
            no_data_entry(axes[0][0], run)
            no_data_entry(axes[1][0], run)
            continue
        e2 = errors[1]
        extra = run.max_error_text(e2, "e2", "rad")
        lin.plot(run.t, e2, run.trusted, color=f"C{i % 10}", label=run.legend_label(extra))
        log.plot(run.t, np.abs(e2), run.trusted, color=f"C{i % 10}", label=run.legend_label())
    lin.apply()
    axes[1][0].set_yscale("log")
    log.apply()
    decorate(axes[0][0], "link-2 tracking error", "", "e2 [rad]")
    decorate(axes[1][0], "link-2 tracking error magnitude (log scale)", "time [s]", "|e2| [rad]")
    figures.append(("fig_estimates_link2_error.png", finish(fig)))

    # Joint errors of every run (estimator on vs off).
    n = joint_count(runs)
    fig, axes = new_figure(meta, "joint tracking errors (upper: joint two, lower: joint one)", n, sharex=True,
                           width=8.5)
    for row, j in enumerate(joint_rows(n)):
        ax = axes[row][0]
        s = Scaled(ax)
        for i, run in enumerate(runs):
            errors = run.errors() if run.kind == "robot" else None
            if errors is None or j >= run.n:
                no_data_entry(ax, run)
                continue
            s.plot(run.t, errors[j], run.trusted, color=f"C{i % 10}",
                   label=run.legend_label(run.max_error_text(errors[j], unit="rad")))
        s.apply()
        decorate(ax, f"{joint_title(j)}: e{j + 1} = q_d{j + 1} - q{j + 1}", "time [s]" if row == n - 1 else "",
                 f"e{j + 1} [rad]")
    figures.append(("fig_estimates_joint_errors.png", finish(fig)))
    return figures


# ----------------------------------------------------------------------------------------------------------------
# Dispatch, check, command line


def plot_generic(meta, runs):
    """Unknown KIND: per-run tracking figures for robot runs and per-run SISO figures for in-process runs."""
    robot = [r for r in runs if r.kind != "series"]
    series = [r for r in runs if r.kind == "series"]
    return (plot_tracking(meta, robot) if robot else []) + (plot_mrac_siso(meta, series) if series else [])


KINDS = {
    "mrac_siso": plot_mrac_siso,
    "step_family": plot_step_family,
    "tracking": plot_tracking,
    "phase": plot_phase,
    "estimates": plot_estimates,
}


def make_figures(exp_dir):
    """[(file name, Figure)] for the experiment in exp_dir. Raises InputError for a bad experiment.json."""
    meta, runs = load_experiment(exp_dir)
    kind = meta.get("plot")
    draw = KINDS.get(kind)
    if draw is None:
        print(f"plot_experiment: unknown plot kind {kind!r} (known: {', '.join(KINDS)}); drawing per-run figures",
              file=sys.stderr)
        draw = plot_generic
    if not runs:
        fig, axes = new_figure(meta, "no runs", 1)
        note_axes(axes[0][0], "experiment.json lists no runs")
        return [("fig_no_runs.png", finish(fig))]
    return draw(meta, runs)


def write_figures(exp_dir):
    paths = []
    for name, fig in make_figures(exp_dir):
        path = os.path.join(exp_dir, name)
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        paths.append(path)
    return paths


def check_pngs(paths):
    """0 if every file decodes and its pixels are not all equal, else 1; one line per file."""
    failed = 0
    for path in paths:
        try:
            pixels = np.asarray(mpimg.imread(path), dtype=float)
        except Exception as e:  # any decoding problem (missing file, not a PNG, truncated) is a failure
            print(f"FAIL {path}: cannot decode ({e})")
            failed += 1
            continue
        std = float(np.std(pixels)) if pixels.size else 0.0
        if pixels.size == 0 or std == 0.0:
            print(f"FAIL {path}: blank (all {pixels.size} pixel values equal, std = {std:g})")
            failed += 1
        else:
            print(f"OK {path}: {pixels.shape[1]}x{pixels.shape[0]}, pixel std = {std:.4f}")
    return 1 if failed else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="check the given PNG files instead of plotting")
    ap.add_argument("paths", nargs="+", help="EXPERIMENT_DIR, or PNG files with --check")
    args = ap.parse_args(argv)
    if args.check:
        return check_pngs(args.paths)
    if len(args.paths) != 1:
        ap.error("give exactly one EXPERIMENT_DIR")
    try:
        paths = write_figures(args.paths[0])
    except InputError as e:
        print(f"plot_experiment: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
