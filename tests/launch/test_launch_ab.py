"""bench/launch_ab.py: runs of one scenario by several builds' `ntv launch`, interleaved, and their rates."""
import json
import os
import subprocess
import sys

import pytest

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(SOURCE, "bench", "launch_ab.py")
BIN = os.path.join(os.environ.get("NTVARM_BUILD_DIR", os.path.join(SOURCE, "build")), "bin")


def run(args, tmp_path):
    return subprocess.run([sys.executable, SCRIPT, *args, "--dir", str(tmp_path / "runs")],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=600)


# Two labels for one build, one of them with a per-build setting that does not change the trajectory:
# both ran, every run of both wrote the same plant.csv (lockstep), and there is one ratio per repetition.
def test_two_labels_of_one_build_run_interleaved_and_agree(tmp_path):
    if not os.access(os.path.join(BIN, "ntv"), os.X_OK):
        pytest.skip("no ntv in " + BIN)
    p = run(["--build", f"a={BIN}", "--build", f"b={BIN}", "--build-set", "b=description=another",
             "--scenario", os.path.join(SOURCE, "scenarios", "default.yaml"), "--set", "duration=0.5", "--set", "transient=0",
             "--reps", "2"], tmp_path)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout)
    assert out["build_set"] == {"a": [], "b": ["description=another"]}
    for label in ("a", "b"):
        build = out["builds"][label]
        assert build["all_succeeded"], build
        assert [r["steps"] for r in build["runs"]] == [250, 250]  # 0.5 s at the scenario's 2 ms
        assert all(r["steps_per_s"] > 0 for r in build["runs"])
    assert out["plant_csv_identical_across_builds"]
    assert len(out["rate_ratio_last_to_first"]["by_repetition"]) == 2
    # A B, then B A: the order alternates so that a drift of the machine's load hits both alike.
    order = [line.split(" #")[0] for line in p.stderr.splitlines() if " #" in line]
    assert order == ["a", "b", "b", "a"]


def test_a_build_without_ntv_or_an_unknown_label_is_refused(tmp_path):
    p = run(["--build", f"a={tmp_path}", "--scenario", "x.yaml"], tmp_path)
    assert p.returncode != 0 and "LABEL=BIN_DIR" in p.stderr
    if os.access(os.path.join(BIN, "ntv"), os.X_OK):
        p = run(["--build", f"a={BIN}", "--build-set", "c=k=v", "--scenario", "x.yaml"], tmp_path)
        assert p.returncode != 0 and "--build-set" in p.stderr
