# 12 points: PD gains kp x kv on the short tracking scenario (the Slurm and resume tests).
name: gains
scenario: tracking.yaml
axes:
  - {name: kp, path: "controller.controllers[0].params.kp", values: [100, 400, 1600]}
  - {name: kv, path: "controller.controllers[0].params.kv", linear: {from: 10, to: 40, count: 4}}
metrics:
  - {name: e_max, path: tracking.max_abs_error, reduce: max}
  - {name: e1_rms, path: "tracking.rms_error[0]"}
  - {name: tau_rms, path: tracking.torque_rms, reduce: max}
  - success
plots:
  - {metric: e_max, x: kp, y: kv}
  - {metric: e1_rms, x: kv}
