"""Runs the default scenario with two controllers, plots the tracking error of joint 1 for each, and prints
their error figures. Usage (from the repository root, after scripts/build.sh):

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/compare_controllers.py [OUTPUT.png]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ntvarm  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
scenario = os.path.join(root, "scenarios", "default.yaml")
duration = float(os.environ.get("NTVARM_EXAMPLE_DURATION", "6"))
laws = {
    "performance-based adaptive (6.12-6.13)": "[{name: c, type: performance_adaptive}]",
    "computed torque (4.3)": "[{name: c, type: computed_torque, params: {kp: 400, kv: 40}}]",
}

fig, ax = plt.subplots(figsize=(8, 4))
for label, controllers in laws.items():
    run = ntvarm.launch(scenario, set={"duration": duration, "transient": min(2.0, duration / 2),
                                       "controller.controllers": controllers})
    states = run.recording.to_numpy("ntvarm/joint_state")
    reference = run.reference
    t = states["sim_time"][: len(reference["t"])]
    e1 = states["q"][: len(t), 0] - reference["q_d1"][: len(t)]
    ax.plot(t, e1, label=label)
    tracking = run.summary["tracking"]
    print(f"{label}: max |e| after {tracking['transient_s']} s = {tracking['max_abs_error']} rad, "
          f"success = {run.success}")
ax.set_xlabel("t [s]")
ax.set_ylabel("e1 = q1 - q_d1 [rad]")
ax.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "compare_controllers.png"
fig.savefig(out, dpi=100)
print(out)
