id: "7.5"
title: "Self-tuning computed torque with the least-squares estimator (link 2 unknown)"
figures: ["Section 7.5"]
plot: estimates
kind: robot
scenario: stct.yaml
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
