# Where does the adaptive law (6.12)-(6.13) stay stable? The 45 degree step of Section 6.5.1 over the
# adaptation gain (1/alpha_m = 1/alpha_v) and the sampling period: the thesis states 500 Hz, at which the
# three largest gains diverge (experiments/6.5.1). One second of each run; e_max is max |e| after 0.5 s.
name: step_rate
title: "6.5.1 step: max |e| after 0.5 s over the adaptation gain and the sampling period"
scenario: ../6.5.1/step.yaml
set: ["duration=1", "transient=0.5"]
axes:
  - name: inv_alpha
    cases:
      - {name: "10", set: ["controller.controllers[0].params.alpha_m=0.1", "controller.controllers[0].params.alpha_v=0.1"]}
      - {name: "2", set: ["controller.controllers[0].params.alpha_m=0.5", "controller.controllers[0].params.alpha_v=0.5"]}
      - {name: "1", set: ["controller.controllers[0].params.alpha_m=1", "controller.controllers[0].params.alpha_v=1"]}
      - {name: "0.5", set: ["controller.controllers[0].params.alpha_m=2", "controller.controllers[0].params.alpha_v=2"]}
      - {name: "0.1", set: ["controller.controllers[0].params.alpha_m=10", "controller.controllers[0].params.alpha_v=10"]}
  - {name: dt, path: dt, values: [0.002, 0.001, 0.0005, 0.0002]}
metrics:
  - {name: e_max, path: tracking.max_abs_error, reduce: max}
  - {name: torque_max, path: tracking.max_abs_torque, reduce: max}
  - success
plots:
  - {metric: e_max, x: dt, y: inv_alpha}
