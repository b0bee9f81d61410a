"""Running a scenario from Python: ntvarm.launch() runs `ntv launch` and returns the run folder's results."""
import csv
import json
import os
import subprocess
import tempfile

from . import _ntvarm
from .recording import Recording


def _yaml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {_yaml_value(x)}" for k, x in v.items()) + "}"
    return str(v)


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    import numpy as np

    header, body = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        try:
            out[name] = np.array([float(r[i]) for r in body])
        except ValueError:
            out[name] = np.array([r[i] for r in body], dtype=object)
    return out


class Run:
    """The folder of one run: summary (dict), plant/reference/commands (dicts of numpy columns from the
    CSV files), recording (a Recording when the run was recorded)."""

    def __init__(self, folder):
        self.folder = os.path.abspath(folder)
        with open(os.path.join(self.folder, "summary.json")) as f:
            self.summary = json.load(f)

    def _csv(self, name):
        path = os.path.join(self.folder, name)
        return _read_csv(path) if os.path.exists(path) else None

    @property
    def plant(self):
        return self._csv("plant.csv")

    @property
    def reference(self):
        return self._csv("reference.csv")

    @property
    def commands(self):
        return self._csv("commands.csv")

    @property
    def recording(self):
        path = os.path.join(self.folder, "recording.mcap")
        return Recording(path) if os.path.exists(path) else None

    @property
    def success(self):
        return bool(self.summary.get("success"))

    def __repr__(self):
        return f"<ntvarm.Run {self.folder!r} success={self.success}>"


def launch(scenario, set=None, run_dir=None, domain=None, plot=False, ntv=None, timeout=None):
    """Runs `ntv launch SCENARIO` and returns its Run. `set` maps scenario key paths to values
    ({"duration": 5, "controller.trajectory.frequency": 1}), as `--set KEY=VALUE`. Raises
    subprocess.CalledProcessError (with the launcher's output) when the launch fails."""
    ntv = ntv or os.path.join(_ntvarm.bin_dir, "ntv")
    run_dir = run_dir or tempfile.mkdtemp(prefix="ntvarm-run-")
    args = [ntv, "launch", str(scenario), "--run-dir", str(run_dir), "--quiet"]
    for key, value in (set or {}).items():
        args += ["--set", f"{key}={_yaml_value(value)}"]
    if domain is not None:
        args += ["--domain", str(domain)]
    if not plot:
        args.append("--no-plot")
    subprocess.run(args, check=True, capture_output=True, text=True, timeout=timeout)
    return Run(run_dir)
