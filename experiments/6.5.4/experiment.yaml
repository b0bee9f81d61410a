# The conditions of 6.5.3 (slow), with m2 changing from 5 kg to 10 kg "at the beginning of the third second",
# t = 2 s.
id: "6.5.4"
title: "Tracking with a varying load: m2 from 5 kg to 10 kg at t = 2 s"
figures: ["Fig. 6.6"]
plot: tracking
kind: robot
scenario: tracking.yaml
conditions:
  - {what: law integration, value: "previous-sample Euler: A_k = A_(k-1) + h (-sigma_(k-1) A_(k-1) - s_(k-1) zeta_(k-1)^T alpha^-1)", source: assumed,
     why: "6.4 says only that the integrals of (6.13) 'are implemented numerically'; this is a fixed-step Euler simulation of the sampled loop; the stability maps show current-sample Euler, implicit Euler and the exact hold"}
  - {what: plant, value: "Bullet btMultiBody (semi-implicit Euler), one step per control period, over DDS in lockstep", source: chosen,
     why: "the project's distributed plant; the in-process RK4 runs of the maps agree with it (docs/results/stability-maps.md)"}
  - {what: torque limit, value: "none", source: assumed, why: "the thesis states none"}
  - {what: sampling rate, value: "500 Hz", source: stated, why: "6.5.4: 'The model and experimental conditions are exactly the same as in the previous experiment' (6.5.3: 500 Hz)"}
  - {what: payload change, value: "m2 5 -> 10 kg at t = 2 s", source: stated, why: "6.5.4: 'at the beginning of the third second'"}
  - {what: judging window, value: "t >= 2 s", source: chosen,
     why: "as 6.5.3; it starts at the load change, so the change is judged; the whole-run figure is printed beside"}
runs:
  - {label: "constant load", set: []}
  - {label: "m2 5 -> 10 kg at 2 s", set: ["plant.payload_changes=[{time: 2.0, link: 1, mass: 10.0}]"]}
claims:
  - text: "the robot tracks well under the load change (|e| < 0.1 rad after 2 s, 5 % of the 2 rad motion)"
    check: stable
    runs: ["m2 5 -> 10 kg at 2 s"]
    value: 0.1
    expected: holds
  - text: "the load change makes a slight difference: the error with the change is larger than without"
    check: worse
    runs: ["m2 5 -> 10 kg at 2 s"]
    than: "constant load"
    metric: max_abs_error
    factor: 1
    expected: holds
plot_options:
  events: [{t: 2.0, label: "m2: 5 -> 10 kg"}]
