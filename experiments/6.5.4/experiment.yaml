# The conditions of 6.5.3 (slow), with m2 changing from 5 kg to 10 kg at the beginning of the third second.
id: "6.5.4"
title: "Tracking with a varying load: m2 from 5 kg to 10 kg at t = 3 s"
figures: ["Fig. 6.6"]
plot: tracking
kind: robot
scenario: tracking.yaml
runs:
  - {label: "constant load", set: []}
  - {label: "m2 5 -> 10 kg at 3 s", set: ["plant.payload_changes=[{time: 3.0, link: 1, mass: 10.0}]"]}
claims:
  - text: "the robot tracks well under the load change (|e| < 0.1 rad after 2 s, 5 % of the 2 rad motion)"
    check: stable
    runs: ["m2 5 -> 10 kg at 3 s"]
    value: 0.1
    expected: holds
  - text: "the load change makes a slight difference: the error with the change is larger than without"
    check: worse
    runs: ["m2 5 -> 10 kg at 3 s"]
    than: "constant load"
    metric: max_abs_error
    factor: 1
    expected: holds
plot_options:
  events: [{t: 3.0, label: "m2: 5 -> 10 kg"}]
