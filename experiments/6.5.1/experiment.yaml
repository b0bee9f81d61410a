id: "6.5.1"
title: "Step responses for 1/alpha_m = 1/alpha_v in {10, 2, 1, 0.5, 0.1}"
figures: ["Fig. 6.2"]
plot: step_family
kind: robot
scenario: step.yaml
settings:
  - {name: stated, label: "500 Hz, as stated", set: []}
  # The nearest setting that reproduces: the adaptive loop oscillates at ~10^3 rad/s in the step transient,
  # which 500 Hz sampling (h omega ~ 2) cannot hold; Section 6.4 says a smaller alpha needs a faster rate.
  - {name: reproducing, label: "5 kHz", set: ["dt=0.0002"]}
runs:
  - {label: "1/alpha = 10", set: ["controller.controllers[0].params.alpha_m=0.1", "controller.controllers[0].params.alpha_v=0.1"]}
  - {label: "1/alpha = 2", set: ["controller.controllers[0].params.alpha_m=0.5", "controller.controllers[0].params.alpha_v=0.5"]}
  - {label: "1/alpha = 1", set: ["controller.controllers[0].params.alpha_m=1", "controller.controllers[0].params.alpha_v=1"]}
  - {label: "1/alpha = 0.5", set: ["controller.controllers[0].params.alpha_m=2", "controller.controllers[0].params.alpha_v=2"]}
  - {label: "1/alpha = 0.1", set: ["controller.controllers[0].params.alpha_m=10", "controller.controllers[0].params.alpha_v=10"]}
claims:
  # "Stable" is judged as |e| staying below the 45 degree step itself after 1 s: a diverging run leaves it
  # by orders of magnitude, a slowly adapting one (1/alpha = 0.1: 0.17 rad at 1 s) stays inside.
  - text: "every step response of the family is stable (|e| < 0.785 rad, the step, after 1 s) at the stated 500 Hz"
    setting: stated
    check: stable
    value: 0.785
    expected: fails  # 1/alpha = 10, 2 and 1 diverge within 30 ms
  - text: "every step response of the family is stable (|e| < 0.785 rad, the step, after 1 s) at 5 kHz"
    setting: reproducing
    check: stable
    value: 0.785
    expected: holds
