id: "6.5.3"
title: "Tracking q_d = 1 + sin(2 pi f t) at f = 0.5 (slow) and f = 2 (fast)"
figures: ["Fig. 6.4", "Fig. 6.5"]
plot: tracking
kind: robot
scenario: tracking.yaml
settings:
  - {name: stated, label: "500 Hz, as stated", set: []}
  - {name: reproducing, label: "5 kHz", set: ["dt=0.0002"]}
runs:
  - {label: "slow, f = 0.5", set: ["controller.trajectory.frequency=0.5"]}
  - {label: "fast, f = 2", set: ["controller.trajectory.frequency=2"]}
claims:
  - text: "slow and fast tracking both stay close to q_d (|e| < 0.1 rad after 2 s) at the stated 500 Hz"
    setting: stated
    check: stable
    value: 0.1
    expected: fails  # the fast case diverges at t = 0.75 s
  - text: "slow tracking: |e| < 0.1 rad after 2 s at the stated 500 Hz"
    setting: stated
    check: stable
    runs: ["slow, f = 0.5"]
    value: 0.1
    expected: holds
  - text: "slow and fast tracking both stay close to q_d (|e| < 0.1 rad after 2 s) at 5 kHz"
    setting: reproducing
    check: stable
    value: 0.1
    expected: holds
