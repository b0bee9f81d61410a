"""ntvarm.launch() runs a lockstep scenario; Recording reads its recording.mcap. Oracles: `recorder export
--csv` of the same file (the C++ exporter, parsed here by Python's csv module) and the plant's own log
(plant.csv, written by the plant node from its Bullet state, not from the bus)."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest

import ntvarm

SCENARIO = os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "default.yaml")
DOMAIN = os.environ.get("NTVARM_DOMAIN_ID")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("run") / "default"
    return ntvarm.launch(SCENARIO, set={"duration": 2.5, "transient": 0.5}, run_dir=folder, domain=DOMAIN,
                         timeout=120)


def test_launch_returns_the_run(run):
    assert run.success, run.summary
    # 2.5 s at 500 Hz: 1250 steps, each logged by the plant.
    assert run.summary["tracking"]["samples"] == 1250
    assert len(run.plant["step"]) == 1250
    assert run.recording is not None


def test_topics_and_counts(run):
    topics = run.recording.topics
    assert topics["ntvarm/joint_state"]["type"] == "ntvarm::msg::JointState"
    # Steps 0..1250: the plant publishes the state after its last step too.
    assert run.recording.count("ntvarm/joint_state") == 1251
    assert run.recording.issues == []


def read_export(folder, topic):
    # recorder export names each file after its topic, '/' replaced by '_'.
    with open(os.path.join(folder, topic.replace("/", "_") + ".csv"), newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("topic", ["ntvarm/joint_state", "ntvarm/joint_command"])
def test_to_numpy_equals_the_csv_export_every_value(run, topic, tmp_path):
    subprocess.run([os.path.join(ntvarm._ntvarm.bin_dir, "recorder"), "export", run.recording.path, "--csv",
                    str(tmp_path)], check=True, capture_output=True)
    header, rows = read_export(tmp_path, topic)
    data = run.recording.to_numpy(topic)
    assert len(rows) == len(data["log_time_ns"])
    columns = {}
    for name, values in data.items():
        if getattr(values, "ndim", 1) == 2:
            for k in range(values.shape[1]):
                columns[f"{name}{k + 1}"] = values[:, k]
        else:
            columns[name] = values
    assert sorted(columns) == sorted(header)
    for i, h in enumerate(header):
        got = columns[h]
        for r, row in enumerate(rows):
            if got.dtype == object:
                assert got[r] == row[i], (h, r)
            elif np.issubdtype(got.dtype, np.floating):
                # 17 significant digits read back to the same double: exact equality.
                assert got[r] == float(row[i]), (h, r)
            else:
                assert int(got[r]) == int(row[i]), (h, r)


def test_states_equal_the_plants_own_log(run):
    states = run.recording.to_numpy("ntvarm/joint_state")
    plant = run.plant
    steps = plant["step"].astype(int)
    by_step = {int(s): i for i, s in enumerate(states["step"])}
    # plant.csv writes 12 significant digits: agreement to 1e-11 relative (and 1e-14 absolute near 0).
    for j in (1, 2):
        logged = plant[f"q{j}"]
        recorded = np.array([states["q"][by_step[s], j - 1] for s in steps])
        assert np.allclose(recorded, logged, rtol=1e-11, atol=1e-14)


def test_to_pandas(run):
    pd = pytest.importorskip("pandas")
    frame = run.recording.to_pandas("ntvarm/joint_state")
    assert isinstance(frame, pd.DataFrame)
    assert {"step", "q1", "q2", "qd1", "qd2"} <= set(frame.columns)
    assert len(frame) == 1251


def test_unknown_topic_and_missing_file(run):
    with pytest.raises(KeyError):
        run.recording.to_numpy("no/such/topic")
    with pytest.raises(RuntimeError):
        ntvarm.Recording("/nonexistent/recording.mcap")


def test_the_docs_example_runs(tmp_path):
    # docs/python.md shows docs/examples/compare_controllers.py: it must run as shown (shortened).
    script = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "examples", "compare_controllers.py")
    out = tmp_path / "compare.png"
    env = dict(os.environ, NTVARM_EXAMPLE_DURATION="1.0")
    r = subprocess.run([sys.executable, script, str(out)], capture_output=True, text=True, env=env, timeout=180)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10000
    assert r.stdout.count("success = True") == 2, r.stdout
