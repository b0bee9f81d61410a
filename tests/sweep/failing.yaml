# One point per way a point can fail, between two good ones: the sweep records each and goes on.
name: failing
scenario: tracking.yaml
axes:
  - name: case
    cases:
      - {name: good}
      # Section 6.5.1 at 1/alpha_m = 1/alpha_v = 10, 500 Hz: the 45 degree step diverges within 30 ms.
      - {name: diverges, label: "adaptive law, 1/alpha = 10, 500 Hz step",
         set: ["controller.controllers=[{name: c, type: performance_adaptive, params: {k: 30, lambda: 20, alpha_m: 0.1, alpha_v: 0.1, alpha_g: 0.0025, sigma_0: 0, sigma_1: 1}}]",
               "controller.trajectory={type: hold, value: 0.7853981633974483}", "plant.q0=[0, 0]", "plant.torque_limit=1e300"]}
      - {name: node_dies, set: ["faults=[{kill: controller, at: 0.3, signal: KILL}]"]}
      - {name: bad_value, set: ["dt=-1"]}
      - {name: good_again, set: ["controller.controllers[0].params.kp=200"]}
metrics:
  - {name: e_max, path: tracking.max_abs_error, reduce: max}
  - tracking.finite
