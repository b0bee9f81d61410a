"""Tests of scripts/plot_experiment.py on small synthetic experiment folders, one per plot KIND.

    /usr/bin/python3 -m unittest tests/experiments/test_plot_experiment.py     (from the repository root)

The folders imitate what `ntv experiment` writes (experiment.json plus robot run folders with plant.csv /
reference.csv / estimates.csv / summary.json, or in-process run folders with series.csv), including a diverged
run (NaN and huge values, fewer rows) and a run folder without its CSV.
"""
import contextlib
import importlib.util
import io
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest
import warnings

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "plot_experiment.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

_spec = importlib.util.spec_from_file_location("plot_experiment", SCRIPT)
pe = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(pe)

DT = 0.002  # the thesis's 500 Hz
DIVERGE_T = 0.3  # where the synthetic diverged run blows up


# ---------------------------------------------------------------------------------------------------------------
# Synthetic folders


def write_csv(path, columns):
    names = list(columns)
    rows = len(columns[names[0]])
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for i in range(rows):
            f.write(",".join(repr(float(columns[c][i])) for c in names) + "\n")


def robot_run(folder, t, q_d, qd_d, q_true, qd_true, tau, noise=None, estimates=None, summary=None):
    """Writes one robot run folder. All per-joint arguments are lists of arrays (n = 2)."""
    os.makedirs(folder, exist_ok=True)
    n = len(q_d)
    step = np.arange(len(t))
    plant = {"step": step, "t": t}
    q = [q_true[j] + (noise[j] if noise is not None else 0.0) for j in range(n)]
    for j in range(n):
        plant[f"q{j + 1}"] = q[j]
    for j in range(n):
        plant[f"qd{j + 1}"] = qd_true[j]
    for j in range(n):
        plant[f"q_true{j + 1}"] = q_true[j]
    for j in range(n):
        plant[f"qd_true{j + 1}"] = qd_true[j]
    for j in range(n):
        plant[f"tau{j + 1}"] = tau[j]
    plant["hold"] = np.zeros(len(t))
    write_csv(os.path.join(folder, "plant.csv"), plant)
    reference = {"step": step, "t": t}
    for j in range(n):
        reference[f"q_d{j + 1}"] = q_d[j][: len(t)]
    for j in range(n):
        reference[f"qd_d{j + 1}"] = qd_d[j][: len(t)]
    write_csv(os.path.join(folder, "reference.csv"), reference)
    if estimates is not None:
        write_csv(os.path.join(folder, "estimates.csv"), estimates)
    if summary is not None:
        with open(os.path.join(folder, "summary.json"), "w") as f:
            json.dump(summary, f)


def second_order_step(t, target, zeta, wn):
    """Step response of a second-order system (zeta < 1), a stand-in for a converging joint."""
    wd = wn * math.sqrt(1 - zeta ** 2)
    x = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    v = np.exp(-zeta * wn * t) * (wn ** 2 / wd) * np.sin(wd * t)
    return target * x, target * v


def write_experiment(folder, meta):
    with open(os.path.join(folder, "experiment.json"), "w") as f:
        json.dump(meta, f)


def claims():
    return [{"text": "synthetic claim", "holds": True, "expected": "holds", "measured": "max |e| = 0.01"}]


def build_step_family(folder):
    t = np.arange(0, 2.0 + DT / 2, DT)
    target = pe.STEP_TARGET_RAD
    runs = []
    for i, (inv_alpha, zeta) in enumerate([(10, 0.3), (1, 0.5), (0.1, 0.8)]):
        name = f"run_{i:02d}"
        q, v = second_order_step(t, target, zeta, 15.0)
        ref = [np.full_like(t, target)] * 2
        robot_run(os.path.join(folder, name), t, ref, [np.zeros_like(t)] * 2, [q, 0.9 * q], [v, 0.9 * v],
                  [50 * (target - q), 20 * (target - q)])
        runs.append({"label": f"1/alpha = {inv_alpha} [500 Hz, as stated]", "dir": name, "setting": "stated"})
    # A run that diverges at DIVERGE_T: growth to huge values, then inf/NaN, and the run stops early.
    k = int(round(DIVERGE_T / DT))
    td = t[: k + 50]
    q = np.where(td < DIVERGE_T, target * td / DIVERGE_T, 1e6 * np.exp((td - DIVERGE_T) * 200))
    q[-5:] = np.nan
    q2 = q.copy()
    q2[-10:] = np.inf
    ref = [np.full_like(td, target)] * 2
    robot_run(os.path.join(folder, "run_03"), td, ref, [np.zeros_like(td)] * 2, [q, q2], [q, q2], [q * 10, q2 * 10],
              summary={"tracking": {"finite": False}, "failure": "", "duration": 2.0})
    runs.append({"label": "1/alpha = 10 [5 kHz, reproducing]", "dir": "run_03", "setting": "reproducing"})
    # A run folder without any CSV.
    os.makedirs(os.path.join(folder, "run_04"))
    runs.append({"label": "1/alpha = 2 [5 kHz, reproducing]", "dir": "run_04", "setting": "reproducing"})
    write_experiment(folder, {"id": "6.5.1", "title": "Step response of the system", "figures": ["Fig. 6.2"],
                              "plot": "step_family", "runs": runs, "claims": claims()})


def tracking_signals(t, f, lag, noise_amplitude=0.0, seed=1):
    q_d = 1 + np.sin(2 * math.pi * f * t)
    qd_d = 2 * math.pi * f * np.cos(2 * math.pi * f * t)
    q_true = [q_d - lag * (1 - np.exp(-t / 0.2)) * np.sin(2 * math.pi * f * t + 0.5), q_d - 0.3 * lag * np.sin(3 * t)]
    qd_true = [np.gradient(q, t) for q in q_true]
    tau = [300 * np.sin(2 * math.pi * f * t) + 100, 80 * np.cos(2 * math.pi * f * t)]
    noise = None
    if noise_amplitude:
        rng = np.random.default_rng(seed)
        noise = [rng.uniform(-noise_amplitude, noise_amplitude, len(t)) for _ in range(2)]
    return [q_d, q_d], [qd_d, qd_d], q_true, qd_true, tau, noise


def build_tracking(folder):
    t = np.arange(0, 4.0 + DT / 2, DT)
    runs = []
    for i, (f, noise) in enumerate([(0.5, 0.0), (2.0, 0.1)]):
        name = f"run_{i:02d}"
        q_d, qd_d, q_true, qd_true, tau, nz = tracking_signals(t, f, 0.03, noise)
        robot_run(os.path.join(folder, name), t, q_d, qd_d, q_true, qd_true, tau, noise=nz,
                  summary={"tracking": {"transient_s": 2.0, "finite": True}})
        runs.append({"label": f"f = {f} Hz" + (" with noise" if noise else ""), "dir": name, "setting": "stated",
                     "figure": "Fig. 6.8" if noise else "Fig. 6.4"})
    runs.append({"label": "missing folder", "dir": "run_09", "setting": "stated"})
    write_experiment(folder, {"id": "6.5.5", "title": "Tracking in measurement noise",
                              "figures": ["Fig. 6.7", "Fig. 6.8"],
                              "plot": "tracking", "runs": runs, "claims": claims(),
                              "events": [{"t": 3.0, "label": "m2: 5 -> 10 kg"}]})


def build_phase(folder):
    t = np.arange(0, 3.0 + DT / 2, DT)
    runs = []
    for i, (group, size) in enumerate([("without training", 0.05), ("with training", 0.01), ("with training", 0.005)]):
        name = f"run_{i:02d}"
        q_d = 1 - np.cos(math.pi * t)
        qd_d = math.pi * np.sin(math.pi * t)
        e = [size * np.exp(-t) * np.sin(5 * t), 0.5 * size * np.exp(-t) * np.sin(7 * t)]
        q_true = [q_d - ej for ej in e]
        qd_true = [np.gradient(q, t) for q in q_true]
        tau = [(1000 if i == 0 else 300) * np.exp(-3 * t) + 100 * np.sin(t), 50 * np.cos(t)]
        robot_run(os.path.join(folder, name), t, [q_d, q_d], [qd_d, qd_d], q_true, qd_true, tau)
        runs.append({"label": f"trial {i + 1}", "dir": name, "setting": "stated", "group": group})
    write_experiment(folder, {"id": "5.3", "title": "MRAC of a two-link manipulator",
                              "figures": ["Fig. 5.3", "Fig. 5.4"],
                              "plot": "phase", "runs": runs, "claims": claims()})


def build_estimates(folder):
    t = np.arange(0, 5.0 + DT / 2, DT)
    q_d = 1 - np.cos(0.5 * math.pi * t)
    qd_d = 0.5 * math.pi * np.sin(0.5 * math.pi * t)
    truth = [0.0, 5.0, 2.5, 0.0]
    # Estimator on: estimates converge to the truth, link-2 error decays to ~1e-5.
    conv = 1 - np.exp(-t / 0.3)
    est = {"step": np.arange(len(t)), "sim_time": t, "valid": (t > 0.1).astype(float), "rank": np.full(len(t), 4),
           "residual": np.exp(-t), "condition": np.full(len(t), 10.0)}
    for i, value in enumerate(truth):
        est[f"zeta{i + 1}"] = value * conv + 0.01 * np.sin(3 * t) * np.exp(-t)
    e_on = [1e-4 * np.sin(t), 0.05 * np.exp(-t / 0.2) * np.cos(4 * t) + 1e-5]
    robot_run(os.path.join(folder, "run_00"), t, [q_d, q_d], [qd_d, qd_d], [q_d - e for e in e_on],
              [qd_d - np.gradient(e, t) for e in e_on], [200 * np.ones_like(t), 30 * np.ones_like(t)], estimates=est,
              summary={"tracking": {"transient_s": 2.0}})
    # Estimator off: link 2 falls.
    e_off = [1e-3 * np.sin(t), q_d - (-math.pi / 2) * (1 - np.exp(-t))]
    robot_run(os.path.join(folder, "run_01"), t, [q_d, q_d], [qd_d, qd_d], [q_d - e for e in e_off],
              [qd_d - np.gradient(e, t) for e in e_off], [200 * np.ones_like(t), np.zeros_like(t)],
              summary={"tracking": {"transient_s": 2.0}})
    write_experiment(folder, {"id": "7.5", "title": "Self-tuning computed torque", "figures": ["Fig. 7.2"],
                              "plot": "estimates", "claims": claims(),
                              "parameter_names": ["T2zz", "m2", "m2*c2x", "m2*c2y"], "true_parameters": truth,
                              "runs": [{"label": "estimator on", "dir": "run_00", "setting": "stated"},
                                       {"label": "estimator off", "dir": "run_01", "setting": "stated"}]})


def build_mrac_siso(folder):
    t = np.arange(0, 10.0 + 0.0025, 0.005)
    runs = []
    for i, (name, scale, diverge) in enumerate([("run_00", 0.02, False), ("run_01", 2.0, False), ("run_02", 1, True)]):
        y_m = 2 * (1 - np.cos(math.pi * t))
        e = scale * np.exp(-t) * np.sin(10 * t)
        tt = t
        summary = {"tracking": {"transient_s": 2.0, "finite": not diverge},
                   "mrac": {"claimed_bound": 0.04, "diverged": diverge, "divergence_time": 1.0 if diverge else None}}
        if diverge:
            keep = t <= 1.0
            tt, y_m, e = t[keep], y_m[keep], np.where(t[keep] < 0.9, 0.01, 1e12)[: keep.sum()]
        y = y_m + e
        cols = {"time": tt, "y_plant": y, "y_model": y_m, "error": e, "control": 20 * y, "reference": 10 * y_m,
                "theta_a": -np.exp(-tt), "theta_b": 0.5 * (1 - np.exp(-tt))}
        os.makedirs(os.path.join(folder, name))
        write_csv(os.path.join(folder, name, "series.csv"), cols)
        with open(os.path.join(folder, name, "summary.json"), "w") as f:
            json.dump(summary, f)
        runs.append({"label": f"experiment {i + 1}", "dir": name, "setting": "", "figure": f"Fig. 5.{i + 1}"})
    os.makedirs(os.path.join(folder, "run_03"))
    with open(os.path.join(folder, "run_03", "series.csv"), "w") as f:
        f.write("time,y_plant,y_model,error,control,reference\n")  # header only
    runs.append({"label": "empty series", "dir": "run_03", "setting": ""})
    write_experiment(folder, {"id": "5.1", "title": "First-order NTV plants", "figures": ["Fig. 5.1", "Fig. 5.2"],
                              "plot": "mrac_siso", "runs": runs, "claims": claims()})


def build_garbage(folder, kind):
    """Runs with every kind of damage: all-NaN rows, a truncated last line with inf, text cells, a header-only
    estimates.csv, an unreadable summary.json, a missing folder; labels and claims with '$' (TeX math)."""
    files = {
        "r_nan/plant.csv": "step,t,q1,q2,qd1,qd2,q_true1,q_true2,qd_true1,qd_true2,tau1,tau2,hold\n"
                           "0,0,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,0\n"
                           "1,0.002,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,1\n",
        "r_nan/reference.csv": "step,t,q_d1,q_d2,qd_d1,qd_d2\n0,0,1,1,0,0\n",
        "r_short/plant.csv": "step,t,q1,q2,qd1,qd2,q_true1,q_true2,qd_true1,qd_true2,tau1,tau2,hold\n"
                             "0,0,0,0,0,0,0,0,0,0,1,1,0\n1,0.002,0.1,0.1,0,0,0.1,0.1,0,0,1e308,inf,0\n2,0.004,1e300\n",
        "r_short/reference.csv": "step,t,q_d1\n0,0,1\n",
        "r_short/estimates.csv": "step,sim_time,valid,rank,residual,condition,zeta1,zeta2\n",
        "r_text/plant.csv": "step,t,q1,q_true1,tau1\n0,abc,x,y,z\n1,0.1,0.2,0.2,3\n",
        "r_series/series.csv": "time,y_plant,y_model,error,control,reference,theta\n"
                               "0,nan,nan,nan,nan,nan,nan\nfoo,1,2,3,4,5,6\n",
        "r_json/summary.json": "[1, 2",
        "r_json/series.csv": "time\n0\n",
    }
    for name, text in files.items():
        os.makedirs(os.path.join(folder, os.path.dirname(name)), exist_ok=True)
        with open(os.path.join(folder, name), "w") as f:
            f.write(text)
    dirs = ("r_nan", "r_short", "r_text", "r_series", "r_json")
    runs = [{"label": d, "dir": d, "group": "with training"} for d in dirs]
    write_experiment(folder, {"id": "x", "title": "damaged $\\alpha$ input", "figures": "Fig. 9.9", "plot": kind,
                              "parameter_names": [None, "m2"], "true_parameters": ["a", 5],
                              "runs": runs + [{"label": "no dir $x"}],
                              "claims": [{"text": "$\\theta_g$ claim"}, "not an object"]})


BUILDERS = {
    "step_family": (build_step_family, ["fig_step_stated.png", "fig_step_reproducing.png"]),
    "tracking": (build_tracking, ["fig_tracking_run_00.png", "fig_tracking_run_01.png", "fig_tracking_run_09.png"]),
    "phase": (build_phase, ["fig_phase_errors.png", "fig_phase_plane.png", "fig_phase_torques.png"]),
    "estimates": (build_estimates, ["fig_estimates_parameters.png", "fig_estimates_link2_error.png",
                                    "fig_estimates_joint_errors.png"]),
    "mrac_siso": (build_mrac_siso, ["fig_siso_run_00.png", "fig_siso_run_01.png", "fig_siso_run_02.png",
                                    "fig_siso_run_03.png", "fig_siso_errors.png"]),
}


# ---------------------------------------------------------------------------------------------------------------
# Tests


def plotted_axes(fig):
    """Axes that draw data (note panels are switched off; secondary y axes belong to their parent)."""
    return [ax for ax in fig.axes if ax.axison and type(ax).__name__ != "SecondaryAxis"]


class PlotExperimentTest(unittest.TestCase):
    """The synthetic folders are built and drawn once (drawing dominates the run time); tests only read them."""

    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory()
        cls.tmp = cls._tmp.name
        cls.folders, cls.figures = {}, {}
        for kind, (build, _) in BUILDERS.items():
            folder = os.path.join(cls.tmp, kind)
            os.makedirs(folder)
            build(folder)
            cls.folders[kind] = folder
            cls.figures[kind] = pe.make_figures(folder)
            for name, fig in cls.figures[kind]:
                fig.savefig(os.path.join(folder, name), dpi=pe.DPI)

    @classmethod
    def tearDownClass(cls):
        pe.plt.close("all")
        cls._tmp.cleanup()

    def build(self, kind):
        return self.folders[kind]

    def drawn(self, kind):
        return dict(self.figures[kind])

    def test_every_kind_draws_its_figures_and_they_pass_the_check(self):
        for kind, (_, expected) in BUILDERS.items():
            with self.subTest(kind=kind):
                names = [name for name, _ in self.figures[kind]]
                self.assertEqual(sorted(names), sorted(expected))
                paths = [os.path.join(self.folders[kind], name) for name in names]
                with contextlib.redirect_stdout(io.StringIO()) as out:
                    self.assertEqual(pe.check_pngs(paths), 0, out.getvalue())

    def test_command_line_writes_prints_and_checks(self):
        # The command line is the same for every KIND; one (the cheapest) keeps the test fast.
        folder = os.path.join(self.tmp, "cli")
        os.makedirs(folder)
        build_step_family(folder)
        out = subprocess.run([PYTHON, SCRIPT, folder], capture_output=True, text=True, timeout=120)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertNotIn("Traceback", out.stderr)
        printed = out.stdout.split()
        self.assertEqual(sorted(os.path.basename(p) for p in printed), sorted(BUILDERS["step_family"][1]))
        check = subprocess.run([PYTHON, SCRIPT, "--check", *printed, os.path.join(folder, "experiment.json")],
                               capture_output=True, text=True, timeout=60)
        self.assertEqual(check.returncode, 1, check.stdout)
        self.assertEqual(check.stdout.count("OK "), len(printed))
        self.assertIn("FAIL " + os.path.join(folder, "experiment.json"), check.stdout)
        check = subprocess.run([PYTHON, SCRIPT, "--check", *printed], capture_output=True, text=True, timeout=60)
        self.assertEqual(check.returncode, 0, check.stdout)

    def test_every_plot_has_title_labels_with_units_and_legend(self):
        for kind in BUILDERS:
            for name, fig in self.figures[kind]:
                with self.subTest(kind=kind, figure=name):
                    self.assertTrue(fig._suptitle is not None and fig._suptitle.get_text())
                    axes = plotted_axes(fig)
                    for ax in axes:
                        self.assertTrue(ax.get_title(), f"{name}: an axes without title")
                        self.assertIn("[", ax.get_ylabel(), f"{name}: y label without unit: {ax.get_ylabel()!r}")
                        self.assertIsNotNone(ax.get_legend(), f"{name}: '{ax.get_title()}' has no legend")
                    # Shared time axes label only the bottom row; every figure with data names its x unit.
                    if axes:
                        self.assertTrue(any("[" in ax.get_xlabel() for ax in axes), f"{name}: no x unit")

    def test_diverged_run_is_marked_and_does_not_stretch_the_axes(self):
        _, runs = pe.load_experiment(self.build("step_family"))
        diverged = runs[3]
        # The synthetic run grows past the divergence threshold at the first sample after DIVERGE_T.
        self.assertIsNotNone(diverged.diverged_at)
        self.assertLessEqual(abs(diverged.diverged_at - DIVERGE_T), DT + 1e-12)
        for r in runs[:3]:
            self.assertIsNone(r.diverged_at, r.label)
        fig = self.drawn("step_family")["fig_step_reproducing.png"]
        for ax in plotted_axes(fig):
            labels = [t.get_text() for t in ax.get_legend().get_texts()]
            self.assertTrue(any("diverged at t = 0.3" in s for s in labels), labels)
            self.assertTrue(any("no data" in s and "no plant.csv or series.csv" in s for s in labels), labels)
            lo, hi = ax.get_ylim()
            # Up to divergence the run stays within [0, 45 deg]: limits a few percent around that, not 1e6.
            self.assertGreater(lo, -0.2)
            self.assertLess(hi, 1.0)

    def test_noise_channel_is_superimposed_only_for_noisy_runs(self):
        figures = self.drawn("tracking")

        def labels(name):
            return [t.get_text() for ax in plotted_axes(figures[name]) for t in ax.get_legend().get_texts()]

        self.assertFalse(any("measurement noise" in s for s in labels("fig_tracking_run_00.png")))
        self.assertTrue(any("measurement noise q1 - q_true1" in s for s in labels("fig_tracking_run_01.png")))
        # The tracking-error legend reports max |e| after the 2 s transient of summary.json.
        self.assertTrue(any("after 2 s" in s for s in labels("fig_tracking_run_00.png")))
        self.assertTrue(any("m2: 5 -> 10 kg" in s for s in labels("fig_tracking_run_00.png")))
        # The missing run folder gets a note panel instead of a traceback.
        missing = figures["fig_tracking_run_09.png"]
        self.assertEqual(plotted_axes(missing), [])
        self.assertIn("missing", " ".join(t.get_text() for ax in missing.axes for t in ax.texts))

    def test_phase_groups_and_errors(self):
        _, runs = pe.load_experiment(self.build("phase"))
        without, with_ = pe.training_groups(runs)
        self.assertEqual([r.dir for r in without], ["run_00"])
        self.assertEqual([r.dir for r in with_], ["run_01", "run_02"])
        # e = q_d - q_true reproduces the synthetic error: repr() round-trips float64 exactly, so only the
        # rounding of q_d - (q_d - e) remains, a few ulp of |q_d| <= 2, i.e. below 1e-15; 1e-12 leaves margin.
        t = runs[0].t
        expected = 0.05 * np.exp(-t) * np.sin(5 * t)
        self.assertLess(float(np.max(np.abs(runs[0].errors()[0] - expected))), 1e-12)
        torques = self.drawn("phase")["fig_phase_torques.png"]
        left, right = plotted_axes(torques)
        self.assertEqual(left.get_ylim(), right.get_ylim())

    def test_estimates_truth_lines_and_names(self):
        fig = self.drawn("estimates")["fig_estimates_parameters.png"]
        axes = plotted_axes(fig)
        self.assertEqual(len(axes), 4)
        self.assertEqual(axes[1].get_ylabel(), "m2 [kg]")
        self.assertEqual(axes[2].get_ylabel(), "m2*c2x [kg m]")
        labels = [t.get_text() for t in axes[1].get_legend().get_texts()]
        self.assertIn("true value 5", labels)
        self.assertTrue(any("estimator off - no estimates" in s for s in labels), labels)

    def test_siso_divergence_time_from_summary_and_empty_series(self):
        _, runs = pe.load_experiment(self.build("mrac_siso"))
        # The data blows up at 0.9 s, before the summary's divergence_time of 1.0 s: the earlier time is shown.
        self.assertAlmostEqual(runs[2].diverged_at, 0.9, delta=1e-9)
        self.assertIsNone(runs[0].diverged_at)
        self.assertFalse(runs[3].usable)
        self.assertIn("series.csv has no rows", runs[3].status())

    def test_damaged_input_gives_figures_not_tracebacks_or_warnings(self):
        for kind in list(BUILDERS) + ["unknown kind"]:
            with self.subTest(kind=kind):
                folder = os.path.join(self.tmp, "damaged_" + kind.replace(" ", "_"))
                os.makedirs(folder)
                build_garbage(folder, kind)
                with warnings.catch_warnings(), contextlib.redirect_stderr(io.StringIO()) as err:
                    warnings.simplefilter("error")  # numpy or matplotlib complaining about the data is a bug here
                    figures = pe.make_figures(folder)
                    paths = []
                    for name, fig in figures:
                        paths.append(os.path.join(folder, name))
                        fig.savefig(paths[-1], dpi=40)
                        pe.plt.close(fig)
                self.assertTrue(paths)
                self.assertEqual("unknown kind" in kind, "unknown plot kind" in err.getvalue())
                with contextlib.redirect_stdout(io.StringIO()):
                    self.assertEqual(pe.check_pngs(paths), 0)
        _, runs = pe.load_experiment(os.path.join(self.tmp, "damaged_tracking"))
        by_dir = {r.dir: r for r in runs}
        self.assertIn("diverged at t = 0.002 s", by_dir["r_short"].status())  # inf torque in the second row
        self.assertIn("1 malformed rows skipped", by_dir["r_short"].status())
        self.assertIn("summary.json unreadable", by_dir["r_json"].status())
        self.assertIn("folder '' missing", runs[-1].status())

    def test_check_rejects_blank_and_undecodable_files(self):
        blank = os.path.join(self.tmp, "blank.png")
        pe.mpimg.imsave(blank, np.ones((20, 30, 3)))
        garbage = os.path.join(self.tmp, "garbage.png")
        with open(garbage, "w") as f:
            f.write("not a png")
        good = os.path.join(self.tmp, "good.png")
        pe.mpimg.imsave(good, np.random.default_rng(0).random((20, 30, 3)))
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            self.assertEqual(pe.check_pngs([good]), 0)
            self.assertEqual(pe.check_pngs([good, blank]), 1)
            self.assertEqual(pe.check_pngs([garbage]), 1)
            self.assertEqual(pe.check_pngs([os.path.join(self.tmp, "absent.png")]), 1)
        text = buf.getvalue()
        self.assertIn(f"FAIL {blank}: blank", text)
        self.assertIn(f"FAIL {garbage}: cannot decode", text)

    def test_bad_experiment_json_is_a_clear_error(self):
        folder = os.path.join(self.tmp, "bad")
        os.makedirs(folder)
        cases = [(None, "experiment.json does not exist"), ('{"runs": 3}', "'runs' must be a list"),
                 ('{"runs": [', "is not valid JSON"), ("[1, 2]", "expected an object")]
        for content, message in cases:
            with self.subTest(message=message):
                if content is not None:
                    with open(os.path.join(folder, "experiment.json"), "w") as f:
                        f.write(content)
                with contextlib.redirect_stderr(io.StringIO()) as err:
                    self.assertEqual(pe.main([folder]), 2)
                self.assertIn(message, err.getvalue())


if __name__ == "__main__":
    unittest.main()
