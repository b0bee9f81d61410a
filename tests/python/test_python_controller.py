"""Controller type `python` in the controller node (embedded interpreter), lockstep runs through ntv launch.
Oracles: the C++ pd_gravity's own run (plant.csv, written by the plant from its Bullet state), the commands
log's controller column (who computed each step), the node's summary (fallback, switches)."""
import json
import os
import subprocess

import numpy as np
import pytest

import ntvarm

HERE = os.path.dirname(os.path.abspath(__file__))
LAW = os.path.join(HERE, "pd_gravity_law.py")
DOMAIN = os.environ.get("NTVARM_DOMAIN_ID")
STEPS = 500  # 1 s at 500 Hz


def scenario(tmp_path, name, controllers, active, extra="", mode="lockstep"):
    text = f"""name: {name}
robot: thesis2link
dt: 0.002
duration: 1
mode: {mode}
seed: 1
transient: 0.5
controller:
  controllers:
{controllers}
  active: {active}
  trajectory: {{type: sine, frequency: 0.5, amplitude: 1, offset: 1}}
{extra}"""
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def python_law(name, args):
    return (f"    - {{name: {name}, type: python, params: {{module: '{LAW}', class: PdGravityLaw, "
            f"args: '{json.dumps(args)}'}}}}\n")


def launch(path, tmp_path):
    return ntvarm.launch(path, run_dir=tmp_path / (path.stem + "-run"), domain=DOMAIN, timeout=180)


def plant_columns(run):
    return {k: v for k, v in run.plant.items() if k not in ("wall_time", "wall_ns")}


def test_python_pd_gravity_equals_the_cpp_law_bit_for_bit(tmp_path):
    cpp = launch(scenario(tmp_path, "cpp", "    - {name: pd, type: pd_gravity, params: {kv: 40, kp: 400}}\n",
                          "pd"), tmp_path)
    py = launch(scenario(tmp_path, "py", python_law("mine", {"kv": 40, "kp": 400}), "mine"), tmp_path)
    assert cpp.success and py.success, (cpp.summary, py.summary)
    a, b = plant_columns(cpp), plant_columns(py)
    assert len(a["step"]) == STEPS
    assert a.keys() == b.keys()
    for name in a:
        if a[name].dtype == object:
            continue
        # Bit for bit: the same doubles, compared as their bit patterns (NaN-safe, -0.0 != 0.0).
        assert np.array_equal(a[name].view(np.uint64), b[name].view(np.uint64)), name
    # The laws did move the arm (a run that holds still would compare equal trivially).
    assert np.ptp(a["q0"] if "q0" in a else a[sorted(k for k in a if k.startswith("q"))[0]]) > 0.1


def test_live_switch_to_and_from_the_python_law(tmp_path):
    controllers = ("    - {name: pd, type: pd_gravity}\n" + python_law("mine", {}))
    extra = "  switches:\n    - {controller: mine, at_step: 150}\n    - {controller: pd, at_step: 350}\n"
    run = launch(scenario(tmp_path, "switch", controllers, "pd", extra),
                 tmp_path)
    assert run.success, run.summary
    who = list(run.commands["controller"])
    assert who[0] == "pd" and who[200] == "mine" and who[-1] == "pd", (who[0], who[200], who[-1])
    assert set(who) == {"pd", "mine"}


def test_an_exception_in_the_law_falls_back_without_killing_the_node(tmp_path):
    run = launch(scenario(tmp_path, "raises", python_law("mine", {"fail_after": 100}), "mine"), tmp_path)
    assert run.summary["nodes"]["controller"]["exit"] == "exit status 0", run.summary["nodes"]
    # The run reaches its end: every step applied, the law's for steps 0..99, the fallback's from step 100
    # (the node also answers the state the plant publishes after its last step: STEPS + 1 commands).
    assert run.summary["plant"]["commands_applied"] == STEPS
    who = list(run.commands["controller"])
    assert len(who) == STEPS + 1
    assert set(who[:100]) == {"mine"} and set(who[100:]) == {"hold"}
    with open(os.path.join(run.folder, "controller_summary.json")) as f:
        node = json.load(f)
    assert node["fallback_active"] and "broke down on purpose" in node["last_event"], node


def test_realtime_the_law_runs_in_the_dds_receive_thread(tmp_path):
    # Realtime: the node answers each state in DDS's receive thread, which takes the GIL for every call.
    run = launch(scenario(tmp_path, "realtime", python_law("mine", {}), "mine", mode="realtime"), tmp_path)
    assert run.summary["nodes"]["controller"]["exit"] == "exit status 0", run.summary["nodes"]
    with open(os.path.join(run.folder, "controller_summary.json")) as f:
        node = json.load(f)
    assert node["receive_thread_states"] > 0 and not node["fallback_active"], node
    assert set(run.commands["controller"]) == {"mine"}


@pytest.mark.parametrize("params, key", [(f"{{module: '{LAW}', class: PdGravityLaw, klass: X}}", "klass"),
                                         (f"{{module: '{LAW}'}}", "class")])
def test_the_launcher_refuses_bad_python_params_before_starting(tmp_path, params, key):
    path = scenario(tmp_path, "bad", f"    - {{name: mine, type: python, params: {params}}}\n", "mine")
    with pytest.raises(subprocess.CalledProcessError) as e:
        launch(path, tmp_path)
    assert f"params.{key}" in e.value.stderr, e.value.stderr
    assert not (tmp_path / "bad-run" / "plant.csv").exists()


@pytest.mark.parametrize("params, what", [("{module: /no/such/law.py, class: PdGravityLaw}", "is not a file"),
                                          (f"{{module: '{LAW}', class: NoSuchLaw}}", "no class 'NoSuchLaw'"),
                                          (f"{{module: '{LAW}', class: PdGravityLaw, args: '[1]'}}",
                                           "JSON object"),
                                          (f"{{module: '{LAW}', class: PdGravityLaw, args: '{{\"kq\": 1}}'}}",
                                           "unexpected keyword argument 'kq'")])
def test_the_node_refuses_a_law_it_cannot_build_with_pythons_message(tmp_path, params, what):
    path = scenario(tmp_path, "nolaw", f"    - {{name: mine, type: python, params: {params}}}\n", "mine")
    try:
        run = launch(path, tmp_path)
        assert not run.success, run.summary
    except subprocess.CalledProcessError:
        pass
    with open(tmp_path / "nolaw-run" / "logs" / "controller.log") as f:
        assert what in f.read()
