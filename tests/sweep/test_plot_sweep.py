"""scripts/plot_sweep.py on synthetic sweep folders (no simulation): the default plots, the seed average,
and figures that are written and not blank, with failed and missing points among the cells."""

import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import plot_sweep  # noqa: E402
import matplotlib.image  # noqa: E402


def make_folder(folder, plots):
    axes = [{"name": "kp", "kind": "log", "path": "kp", "values": ["1", "10", "100"], "labels": ["1", "10", "100"]},
            {"name": "law", "kind": "cases", "path": "", "values": ["pd", "ct"], "labels": ["PD", "CT"]},
            {"name": "seed", "kind": "seeds", "path": "seed", "values": ["1", "2"], "labels": ["1", "2"]}]
    sweep = {"name": "synthetic", "title": "synthetic", "axes": axes,
             "metrics": [{"name": "e", "path": "tracking.e", "reduce": "max"}], "plots": plots}
    with open(os.path.join(folder, "sweep.json"), "w") as f:
        json.dump(sweep, f)
    with open(os.path.join(folder, "sweep.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point", "kp", "law", "seed", "e", "status", "error", "run"])
        point = 0
        for kp in ("1", "10", "100"):
            for law in ("pd", "ct"):
                for seed in ("1", "2"):
                    status, e = "ok", str(float(kp) * (2 if law == "pd" else 1) + float(seed))
                    if kp == "100" and law == "pd":
                        status, e = ("failed", "") if seed == "1" else ("missing", "")
                    w.writerow([point, kp, law, seed, e, status, "", ""])
                    point += 1
    return sweep


class PlotSweep(unittest.TestCase):
    def test_default_plot_is_a_heat_map_of_the_two_varying_axes(self):
        with tempfile.TemporaryDirectory() as d:
            sweep = make_folder(d, [])
            self.assertEqual(plot_sweep.default_plots(sweep), [{"metric": "e", "x": "kp", "y": "law"}])

    def test_seeds_are_averaged_and_failed_points_carry_their_status(self):
        with tempfile.TemporaryDirectory() as d:
            make_folder(d, [])
            _, rows = plot_sweep.load(d)
            values, statuses = plot_sweep.mean_over_seeds(rows, "e", {"kp": "10", "law": "ct"})
            self.assertEqual(sorted(values), [11.0, 12.0])  # kp * 1 + seed, written above
            values, statuses = plot_sweep.mean_over_seeds(rows, "e", {"kp": "100", "law": "pd"})
            self.assertEqual(values, [])
            self.assertEqual(sorted(statuses), ["failed", "missing"])

    def test_figures_are_written_and_not_blank(self):
        with tempfile.TemporaryDirectory() as d:
            make_folder(d, [{"metric": "e", "x": "kp", "y": "law"}, {"metric": "e", "x": "kp", "y": ""}])
            r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "plot_sweep.py"), d],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            for name in ("sweep_e_kp_law.png", "sweep_e_kp.png"):
                image = matplotlib.image.imread(os.path.join(d, name))
                self.assertGreater(image.std(), 0.01, name)

    def test_an_unknown_axis_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            make_folder(d, [])
            r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "plot_sweep.py"), d,
                                "--metric", "e", "--x", "nope"], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("no axis", r.stderr)


if __name__ == "__main__":
    unittest.main()
