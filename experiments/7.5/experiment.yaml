id: "7.5"
title: "Self-tuning computed torque with the least-squares estimator (link 2 unknown)"
figures: ["Section 7.5"]
plot: estimates
kind: robot
scenario: stct.yaml
conditions:
  - {what: sampling rate, value: "1 kHz", source: chosen,
     why: "Section 7.5 states no rate; the stability map of 7.5 (docs/results/stability-maps.md) shows from which rate the claims hold"}
  - {what: law integration, value: "none: (7.2) has no adaptive differential equation; the RLS of (7.64)-(7.66) is discrete, the filters of (7.57) exact for held torques", source: stated,
     why: "(7.2), (7.64)-(7.66)"}
  - {what: estimator, value: "RLS with directional forgetting 0.999 per step, filter pole 10 1/s, an estimate every 10 steps used 1 step after its stamp", source: chosen,
     why: "the thesis gives no numbers for the estimator's schedule or forgetting"}
  - {what: judging window, value: "t >= 3 s", source: chosen, why: "'converges very fast': the estimate settles within 1 s; the whole-run figure is printed beside"}
  - {what: plant, value: "Bullet btMultiBody (semi-implicit Euler), one step per control period, over DDS in lockstep", source: chosen,
     why: "the project's distributed plant"}
  - {what: torque limit, value: "none", source: assumed, why: "the thesis states none"}
runs:
  - {label: "estimator on", set: []}
claims:
  - text: "the estimates of m2 and m2 c2x converge to 5 kg and 2.5 kg m (within 1 %)"
    check: estimate
    parameters: [5.0, 2.5]
    indices: [1, 2]  # the planar estimate is [Izz, m2, m2 c2x, m2 c2y] of link 2
    tolerance: 0.01
    expected: holds
  - text: "the link-2 tracking error converges to practically zero (|e2| < 1e-3 rad after 3 s)"
    check: bound
    joint: 2
    value: 0.001
    expected: holds
plot_options:
  parameter_names: ["I2zz (about the joint)", "m2", "m2 c2x", "m2 c2y"]
  true_parameters: [1.25, 5.0, 2.5, 0.0]  # point mass 5 kg at the tip of l2 = 0.5 m
