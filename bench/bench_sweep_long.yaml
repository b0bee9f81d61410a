# bench/bench_sweep.py --sweep bench/bench_sweep_long.yaml: 8 points whose run (3000 lockstep steps) costs
# more than its start-up, to see whether concurrent points still pay when each one keeps a CPU busy.
name: long_gains
scenario: ../tests/sweep/tracking.yaml
set: ["duration=3", "dt=0.001"]
axes:
  - {name: kp, path: "controller.controllers[0].params.kp", values: [100, 400, 1600, 3200]}
  - {name: kv, path: "controller.controllers[0].params.kv", values: [20, 40]}
metrics:
  - {name: e_max, path: tracking.max_abs_error, reduce: max}
