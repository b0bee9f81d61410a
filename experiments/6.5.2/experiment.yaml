# The thesis repeats 6.5.1 "with the same initial values" and does not restate alpha_m = alpha_v:
# 1/alpha = 0.5 is used (a reading, stated here and in the summary).
id: "6.5.2"
title: "Effect of the feedback gain K in {10, 30, 60, 100} I (1/alpha = 0.5)"
figures: ["Fig. 6.3"]
plot: step_family
kind: robot
scenario: step.yaml
settings:
  - {name: stated, label: "500 Hz, as stated", set: ["controller.controllers[0].params.alpha_m=2", "controller.controllers[0].params.alpha_v=2"]}
  - {name: reproducing, label: "5 kHz", set: ["dt=0.0002", "controller.controllers[0].params.alpha_m=2", "controller.controllers[0].params.alpha_v=2"]}
runs:
  - {label: "K = 10", set: ["controller.controllers[0].params.k=10"]}
  - {label: "K = 30", set: ["controller.controllers[0].params.k=30"]}
  - {label: "K = 60", set: ["controller.controllers[0].params.k=60"]}
  - {label: "K = 100", set: ["controller.controllers[0].params.k=100"]}
claims:
  - text: "K = 10 is worse than K = 100 (500 Hz, as stated)"
    setting: stated
    check: worse
    runs: ["K = 10"]
    than: "K = 100"
    metric: max_abs_error
    expected: holds
  - text: "K = 10 is worse than K = 100 (5 kHz)"
    setting: reproducing
    check: worse
    runs: ["K = 10"]
    than: "K = 100"
    metric: max_abs_error
    expected: holds
  - text: "the step response improves with K: K = 30 worse than K = 60 (500 Hz)"
    setting: stated
    check: worse
    runs: ["K = 30"]
    than: "K = 60"
    metric: rms_error
    expected: holds
