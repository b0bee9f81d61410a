# Section 5.1: first-order NTV plants under the sigma-modified law (5.4)/(5.8), sigma = 1, alpha = 0.001, all
# initial parameters 0, model y_m' + 10 y_m = 20 (1 - cos pi t). In process (not a robot).
id: "5.1"
title: "First-order NTV plants: experiments 1 and 2 of Section 5.1"
figures: ["Fig. 5.1", "Fig. 5.2"]
plot: mrac_siso
kind: mrac_5_1
conditions:
  - {what: sampling rate, value: "none: the law runs in continuous time with the plant (RK4, 0.25 ms steps)", source: chosen,
     why: "Chapter 5 states no sampling rate; halving the step changes max |e| by < 1e-5 (tests/mrac)"}
  - {what: law integration, value: "integrated with the plant by RK4 (no sample-and-hold)", source: chosen,
     why: "the law (5.8) is a differential equation and Chapter 5 simulates it as one"}
  - {what: judging window, value: "t >= 2 s", source: chosen,
     why: "Figs. 5.1-5.2 show whole runs and name no window; 2 s = two leakage time constants 1/sigma; the whole-run figure is printed beside"}
  - {what: theta_b projection, value: "none: the law as stated", source: stated, why: "(5.4)/(5.8)"}
runs:
  - {label: "experiment 1", which: 1, projection: true}
  - {label: "experiment 2, law as stated", which: 2, projection: false}
  - {label: "experiment 2 with the theta_b projection", which: 2, projection: true}
  - {label: "experiment 1, law as stated (no theta_b projection)", which: 1, projection: false}
claims:
  - text: "experiment 1: |e| < 0.04 after the transient (with theta_b kept away from the singular 1 - theta_b = 0)"
    check: bound
    runs: ["experiment 1"]
    value: 0.04
    conditions:
      - {what: theta_b projection, value: "theta_b <= 1 - b_min, b_min = 1/3", source: chosen,
         why: "the law as stated drives 1 - theta_b through 0 at t = 0.034 s (the last claim); b_p >= 1/3 is known"}
    expected: holds
  - text: "experiment 2, the law as stated: |e| within 2 % of the model output (0.02 x mean |y_m| = 0.040) over the whole run"
    check: bound
    runs: ["experiment 2, law as stated"]
    value: 0.040
    window: whole_run
    conditions:
      - {what: judging window, value: "whole run", source: assumed, why: "Fig. 5.2 plots the whole run and names no window"}
    expected: holds
  - text: "experiment 2 with the theta_b projection theta_b <= 0 (b_min = 1): |e| within 0.040 after the transient"
    check: bound
    runs: ["experiment 2 with the theta_b projection"]
    value: 0.040
    conditions:
      - {what: theta_b projection, value: "theta_b <= 1 - b_min, b_min = 1", source: chosen,
         why: "the tightest set the known bound 2 + sin 4t >= 1 allows; not in the thesis, and it costs the claim"}
    expected: fails  # measured 0.0410: the projection, not the law, misses
    band: [0.0402, 0.0418]  # +-2 % of 0.0410; the integration error is < 1e-5 (step halving)
  - text: "experiment 1 with the law exactly as stated: |e| < 0.04"
    check: bound
    runs: ["experiment 1, law as stated (no theta_b projection)"]
    value: 0.04
    expected: fails  # 1 - theta_b crosses 0 at t = 0.034 s and the control law divides by it
    band: [1.0, .inf]  # fails by orders of magnitude (4-72 or a numerical divergence), never narrowly
