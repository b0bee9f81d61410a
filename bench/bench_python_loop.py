"""The controller node's lockstep step rate with the Python PD + gravity law against the C++ pd_gravity:
    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python_loop.py [--steps N] [--rounds R]
prints one JSON object: per law the plant's lockstep wall time per step (plant_summary's wall_time_s over
its steps; the plant waits for every command, so this is the whole loop: state out, controller, command
back) and the step rate, medians over R rounds that alternate the two laws, and the difference."""
import argparse
import json
import os
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "build", "python"))
import ntvarm  # noqa: E402

LAW = os.path.join(HERE, "..", "tests", "python", "pd_gravity_law.py")
LAWS = {
    "cpp": "{name: pd, type: pd_gravity, params: {kv: 40, kp: 400}}",
    "python": f"{{name: pd, type: python, params: {{module: '{os.path.abspath(LAW)}', class: PdGravityLaw, "
              "args: '{\"kv\": 40, \"kp\": 400}'}}",
}


def run(folder, law, steps):
    path = os.path.join(folder, f"{law}.yaml")
    with open(path, "w") as f:
        f.write(f"name: bench_{law}\nrobot: thesis2link\ndt: 0.002\nduration: {steps * 0.002}\nmode: lockstep\n"
                f"transient: 0\ncontroller:\n  controllers:\n    - {LAWS[law]}\n"
                "  trajectory: {type: sine, frequency: 0.5, amplitude: 1, offset: 1}\n")
    r = ntvarm.launch(path, run_dir=tempfile.mkdtemp(dir=folder), timeout=600)
    if not r.success:
        raise SystemExit(f"{law}: the run failed: {r.summary.get('failure')}")
    plant = r.summary["plant"]
    return plant["wall_time_s"] / plant["steps"] * 1e6


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--steps", type=int, default=5000)
    p.add_argument("--rounds", type=int, default=3)
    a = p.parse_args()
    us = {"cpp": [], "python": []}
    with tempfile.TemporaryDirectory() as folder:
        for i in range(a.rounds):
            for law in (["cpp", "python"] if i % 2 == 0 else ["python", "cpp"]):
                us[law].append(run(folder, law, a.steps))
    out = {"steps": a.steps, "rounds": a.rounds, "load_average": os.getloadavg()[0]}
    for law, values in us.items():
        m = statistics.median(values)
        out[law] = {"us_per_step": m, "steps_per_s": 1e6 / m, "us_per_step_rounds": values}
    out["python_extra_us_per_step"] = out["python"]["us_per_step"] - out["cpp"]["us_per_step"]
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
