# Section 5.1: first-order NTV plants under the sigma-modified law (5.4)/(5.8), sigma = 1, alpha = 0.001, all
# initial parameters 0, model y_m' + 10 y_m = 20 (1 - cos pi t). In process (not a robot).
id: "5.1"
title: "First-order NTV plants: experiments 1 and 2 of Section 5.1"
figures: ["Fig. 5.1", "Fig. 5.2"]
plot: mrac_siso
kind: mrac_5_1
runs:
  - {label: "experiment 1", which: 1, projection: true}
  - {label: "experiment 2", which: 2, projection: true}
  - {label: "experiment 1, law as stated (no theta_b projection)", which: 1, projection: false}
claims:
  - text: "experiment 1: |e| < 0.04 after the transient (with theta_b kept away from the singular 1 - theta_b = 0)"
    check: bound
    runs: ["experiment 1"]
    value: 0.04
    expected: holds
  - text: "experiment 2: |e| within about 2 % of the model output (0.02 x mean |y_m| = 0.040)"
    check: bound
    runs: ["experiment 2"]
    value: 0.040
    expected: fails  # measured 0.041: a narrow miss
  - text: "experiment 1 with the law exactly as stated: |e| < 0.04"
    check: bound
    runs: ["experiment 1, law as stated (no theta_b projection)"]
    value: 0.04
    expected: fails  # 1 - theta_b crosses 0 at t = 0.034 s and the control law divides by it
